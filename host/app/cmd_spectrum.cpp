#include <cstdio>

#include "app/commands.h"
#include "app/options.h"
#include "app/progress.h"
#include "common/error.h"
#include "io/atomic_file.h"
#include "io/experiment.h"
#include "io/manifest.h"
#include "io/npy.h"
#include "io/points_file.h"
#include "io/spectrum_files.h"
#include "samplers/poisson.h"
#include "spectrum/check.h"
#include "theory/jitter_theory.h"

namespace stochspec {

Command addSpectrumCommand(CLI::App& app, const GlobalOptions& global) {
  CLI::App* cmd = app.add_subcommand("spectrum", "Spectral statistics of one sampling strategy");
  auto key = std::make_shared<std::string>();
  auto n = std::make_shared<long long>(256), m = std::make_shared<long long>(20), k = std::make_shared<long long>(512);
  auto seed = std::make_shared<std::uint32_t>(1);
  auto batch = std::make_shared<int>(0);
  auto precision = std::make_shared<std::string>(precisionName(Precision::exact32acc64));
  auto dump = std::make_shared<std::string>(), out = std::make_shared<std::string>(outputRoot() + "/spectrum");
  cmd->add_option("-s,--sampler", *key, "Sampler key, e.g. jitter, gjitter:0.1, poisson")->required();
  cmd->add_option("-n,--points", *n, "Points per realization")->check(inBound(kPointsBound))->capture_default_str();
  cmd->add_option("-m,--realizations", *m, "Realizations M")->check(inBound(kRealizationsBound))->capture_default_str();
  cmd->add_option("-r,--resolution", *k, "Frequency grid K×K (even)")
      ->check(inBound(kGridBound))
      ->capture_default_str();
  cmd->add_option("--seed", *seed, "Seed of the counter-based random numbers")
      ->check(inBound(kSeedBound))
      ->capture_default_str();
  cmd->add_option("--precision", *precision, "Precision mode: naive32, exact32, exact32-acc64, fp64")
      ->capture_default_str();
  cmd->add_option("--batch", *batch, "Realizations per submission (0 = automatic)")
      ->check(inBound({"the batch", 0, kRealizationsBound.hi}))
      ->capture_default_str();
  cmd->add_option("--dump-points", *dump, "Write the points used to FILE (UTK text)")
      ->check(nonEmptyPath("the points file"));
  auto rings = std::make_shared<std::string>("centred");
  cmd->add_option("--rings", *rings, "Radial rings: centred [r-1/2, r+1/2) or psa [r, r+1)")->capture_default_str();
  addOutOption(cmd, out, "Output folder")->capture_default_str();
  auto shard = std::make_shared<ShardOptions>();
  addShardOptions(cmd, shard);
  auto method = std::make_shared<MethodOptions>();
  addMethodOptions(cmd, method);
  return [=, &global] {
    SpectrumJob job;
    job.rings = parseRingBinning(*rings);
    job.run.spec = parseSamplerKey(*key);
    validatePointCount(job.run.spec, *n);
    validateGrid(*k, *m);
    job.options.precision = parsePrecision(*precision);
    applyMethodOptions(*method, job.options);
    if (!dump->empty()) checkPointsInMemory("--dump-points", *n, *m);
    job.run.n = int(*n);
    job.run.seed = *seed;
    job.options.k = int(*k);
    job.options.realizations = int(*m);
    job.options.batch = *batch;
    job.outDir = *out;
    job.dumpPoints = *dump;
    job.stem = stemForKey(job.run.spec.key);
    job.label = job.run.spec.key;
    applyShardOptions(*shard, global, job);
    ensureWritableDir(job.outDir);
    if (!job.dumpPoints.empty())
      ensureWritableDir(job.dumpPoints.parent_path().empty() ? "." : job.dumpPoints.parent_path());
    return withContexts(global, [&](const std::vector<vk::Context*>& devices) {
      nlohmann::json manifest = runSpectrumJob(devices, job);
      return manifest["check"]["passed"].get<bool>() ? 0 : int(Exit::checkFailed);
    });
  };
}

}  // namespace stochspec
