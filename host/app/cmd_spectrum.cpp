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
namespace {

const char* kNormalization =
    "S(w) = (1/N) sum_j exp(-2 pi i w.x_j); mean = <S>; amplitude = |<S>|; periodogram = N <|S|^2>; "
    "variance = N (V(Re S) + V(Im S)), unbiased (M - 1); pixel (x, y) <-> w = (x - K/2, y - K/2)";

nlohmann::json samplerJson(const SamplerRun& run) {
  nlohmann::json j = {
      {"key", run.spec.key}, {"n", run.n}, {"seed", run.seed}, {"generated_on", run.spec.onGpu() ? "device" : "host"}};
  if (run.spec.family == Family::gjitter) j["sigma_fraction_of_spacing"] = run.spec.sigma;
  if (run.spec.family == Family::poisson) {
    j["relative_radius"] = run.spec.poissonRadius;
    j["min_distance"] = poissonMinDistance(run.n, run.spec.poissonRadius);
    j["method"] = "dart throwing on the torus, counter-based candidates";
  }
  return j;
}

}  // namespace

nlohmann::json writeSpectrumOutputs(vk::Context& ctx, const SpectrumOutputs& out, const SpectrumOptions& options,
                                    const SpectrumResult& result, const CheckResult& check) {
  const double spectrumMs = result.spectrumMs();
  const int m = options.realizations;
  if (m < 2)
    std::fprintf(stderr,
                 "stochspec: warning: %s: M = 1, so the variance of the spectrum is undefined and written as NaN "
                 "(use -m 2 or more)\n",
                 out.stem.c_str());
  nlohmann::json manifest =
      provenanceJson(&ctx.info, {{"label", out.label},
                                 {out.originKey, out.origin},
                                 {"config",
                                  {{"k", options.k},
                                   {"realizations", m},
                                   {"batch", result.batch},
                                   {"precision", precisionName(options.precision)},
                                   {"rings", ringBinningName(out.rings)}}},
                                 {"normalization", kNormalization},
                                 {"timings",
                                  {{"gpu_ms", result.gpuMs},
                                   {"spectrum_ms", spectrumMs},
                                   {"spectrum_ms_per_realization", spectrumMs / m},
                                   {"wall_ms", result.wallMs},
                                   {"source", ctx.timestamps ? "timestamps" : "unavailable"}}},
                                 {"check",
                                  {{"passed", check.passed},
                                   {"points_max_diff", check.pointsMaxDiff},
                                   {"frequencies", check.frequencies},
                                   {"mean_max_abs_error", check.meanMaxError},
                                   {"periodogram_max_rel_error", check.periodogramMaxError},
                                   {"variance_max_rel_error", check.varianceMaxError},
                                   {"mean_tolerance", kMeanTolerance},
                                   {"moment_tolerance", kMomentTolerance},
                                   {"worst_frequency", check.worstFrequency},
                                   {"failures", check.failures},
                                   {"skipped", check.skipped}}},
                                 {"outputs", {{"exr", out.stem + ".exr"}, {"radial_csv", out.stem + ".radial.csv"}}}});
  const std::vector<std::string> comments = {
      "stochspec " + std::string(STOCHSPEC_VERSION) + " (" + kGitCommit + ")",
      "label: " + out.label,
      out.originComment,
      "device: " + ctx.info.name + " (" + ctx.info.driver + " " + ctx.info.driverInfo + ")",
      "command: " + commandLine(),
      "normalization: " + std::string(kNormalization),
      std::string("rings: ") + ringBinningComment(out.rings) +
          "; anisotropy_db = 10 log10(var/mean^2) of the periodogram (nan for ring 0, DC alone)"};
  writeSpectrumExr(out.outDir / (out.stem + ".exr"), result.stats);
  writeRadialCsv(out.outDir / (out.stem + ".radial.csv"), radialAverage(result.stats, out.rings), comments,
                 out.extraColumns);
  if (!out.dumpPoints.empty()) writeUtkText(out.dumpPoints, result.points);
  if (out.gallery) {
    PointSet first = result.points;
    first.realizations = 1;
    first.xy.resize(2 * std::size_t(first.n));
    writeUtkText(out.outDir / (out.stem + ".points.txt"), first);
    const auto& s = result.stats;
    std::vector<float> images;
    for (const auto* channel : {&s.periodogram, &s.amplitude, &s.variance})
      for (double v : *channel) images.push_back(float(v));
    writeNpyFloat32(out.outDir / (out.stem + ".spectra.npy"), images, {3, s.k, s.k});
  }
  writeJsonFile(out.outDir / (out.stem + ".json"), manifest);
  std::fprintf(stderr, "stochspec: %s: %.2f ms per realization on %s; check %s\n", out.stem.c_str(), spectrumMs / m,
               ctx.info.name.c_str(), check.passed ? "passed" : "FAILED");
  return manifest;
}

nlohmann::json runSpectrumJob(vk::Context& ctx, const SpectrumJob& job) {
  SpectrumOptions options = job.options;
  options.keepAllPoints = !job.dumpPoints.empty();
  Progress progress(job.stem);
  options.progress = [&progress](int done, int total) { progress.update(done, total); };
  SpectrumResult result = computeSpectrum(ctx, job.run, options);
  CheckResult check = checkAgainstCpu(job.run, options, result);
  SpectrumOutputs out;
  out.outDir = job.outDir;
  out.dumpPoints = job.dumpPoints;
  out.stem = job.stem;
  out.label = job.label;
  out.gallery = job.gallery;
  out.rings = job.rings;
  out.originKey = "sampler";
  out.origin = samplerJson(job.run);
  out.originComment = "sampler: " + job.run.spec.key + "  n: " + std::to_string(job.run.n) +
                      "  realizations: " + std::to_string(options.realizations) + "  k: " + std::to_string(options.k) +
                      "  seed: " + std::to_string(job.run.seed);
  out.extraColumns = radialTheoryColumns(job.run.spec, job.run.n, options.k);
  return writeSpectrumOutputs(ctx, out, options, result, check);
}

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
  return [=, &global] {
    SpectrumJob job;
    job.rings = parseRingBinning(*rings);
    job.run.spec = parseSamplerKey(*key);
    validatePointCount(job.run.spec, *n);
    validateGrid(*k, *m);
    job.options.precision = parsePrecision(*precision);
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
    ensureWritableDir(job.outDir);
    if (!job.dumpPoints.empty())
      ensureWritableDir(job.dumpPoints.parent_path().empty() ? "." : job.dumpPoints.parent_path());
    return withContext(global, [&](vk::Context& ctx) {
      nlohmann::json manifest = runSpectrumJob(ctx, job);
      return manifest["check"]["passed"].get<bool>() ? 0 : int(Exit::checkFailed);
    });
  };
}

}  // namespace stochspec
