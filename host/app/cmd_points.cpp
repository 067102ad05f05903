// `stochspec points`: realizations from the sampler stage, the very points `spectrum` would analyze, written to a
// file that `analyze` (or UTK, PSA, any script) reads back bit for bit.
#include <cctype>
#include <cstdio>

#include "app/commands.h"
#include "app/options.h"
#include "common/error.h"
#include "io/atomic_file.h"
#include "io/points_file.h"
#include "samplers/gpu_samplers.h"

namespace stochspec {

Command addPointsCommand(CLI::App& app, const GlobalOptions& global) {
  CLI::App* cmd = app.add_subcommand("points", "Generate point sets and write them (UTK text, or UTK .bin)");
  auto key = std::make_shared<std::string>();
  auto n = std::make_shared<long long>(256), m = std::make_shared<long long>(20);
  auto seed = std::make_shared<std::uint32_t>(1);
  auto file = std::make_shared<std::string>();
  cmd->add_option("-s,--sampler", *key, "Sampler key, e.g. jitter, gjitter:0.1, poisson")->required();
  cmd->add_option("-n,--points", *n, "Points per realization")->check(inBound(kPointsBound))->capture_default_str();
  cmd->add_option("-m,--realizations", *m, "Realizations M")->check(inBound(kRealizationsBound))->capture_default_str();
  cmd->add_option("--seed", *seed, "Seed of the counter-based random numbers")
      ->check(inBound(kSeedBound))
      ->capture_default_str();
  cmd->add_option("-o,--output", *file, "Output file: UTK text, or UTK .bin (f64) when it ends in .bin")
      ->required()
      ->check(nonEmptyPath("the output file"));
  return [=, &global] {
    SamplerRun run;
    run.spec = parseSamplerKey(*key);
    validatePointCount(run.spec, *n);
    checkPointsInMemory("points", *n, *m);
    run.n = int(*n);
    run.seed = *seed;
    const std::filesystem::path path = *file;
    std::string ext = path.extension().string();
    for (char& c : ext) c = char(std::tolower(static_cast<unsigned char>(c)));  // as readPoints detects it
    ensureWritableDir(path.parent_path().empty() ? "." : path.parent_path());
    return withContext(global, [&](vk::Context& ctx) {
      const PointSet points = samplePoints(ctx, run, int(*m));
      if (ext == ".bin")
        writeUtkBin(path, points);
      else
        writeUtkText(path, points);
      std::fprintf(stderr, "stochspec: wrote %s: %d realizations of %d %s points (seed %u) from %s\n",
                   path.string().c_str(), points.realizations, points.n, run.spec.key.c_str(), run.seed,
                   run.spec.onGpu() ? ctx.info.name.c_str() : "the host");
      return 0;
    });
  };
}

}  // namespace stochspec
