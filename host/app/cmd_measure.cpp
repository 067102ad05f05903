// `stochspec measure -s KEY -n N -m M`: the spatial measures (pair correlation, discrepancies, minimum distance)
// of the points `spectrum` would analyze for the same settings (docs/measures.md).
#include <cstdio>

#include "app/commands.h"
#include "app/options.h"
#include "app/progress.h"
#include "common/error.h"
#include "io/atomic_file.h"
#include "measures/measure_files.h"
#include "samplers/gpu_samplers.h"

namespace stochspec {

void addMeasureOptions(CLI::App* cmd, const std::shared_ptr<std::string>& measures,
                       const std::shared_ptr<long long>& bins, const std::string& measuresHelp) {
  cmd->add_option("--measures", *measures, measuresHelp);
  cmd->add_option("--bins", *bins, "Pair-correlation bins over r in [0, 1/2) (width 1/(2 bins)), 1 to 512")
      ->check(inBound({"the number of pcf bins", 1, gpu::kMeasureMaxBins}))
      ->capture_default_str();
}

MeasureOptions measureOptions(const std::string& measures, long long bins, int n) {
  MeasureOptions options;
  try {
    options.measures = parseMeasures(measures);
  } catch (const Error& e) {
    throw Error(e.code(), std::string("--measures: ") + e.what());
  }
  options.bins = int(bins);
  validateMeasureOptions(options, n);
  return options;
}

MeasuresResult runMeasures(vk::Context& ctx, const PointSet& points, MeasureOptions options, const std::string& stem) {
  Progress progress(stem + " measures");
  options.progress = [&progress](double done) { progress.update(int(done * 1000), 1000); };
  MeasuresResult r = computeMeasures(ctx, points, options);
  std::fprintf(stderr, "stochspec: %s: measures %s, %.1f ms per realization on %s\n", stem.c_str(),
               measuresName(options.measures).c_str(), r.pairMs / r.realizations, ctx.info.name.c_str());
  return r;
}

Command addMeasureCommand(CLI::App& app, const GlobalOptions& global) {
  CLI::App* cmd =
      app.add_subcommand("measure", "Pair correlation, L2 discrepancies and minimum distance of a strategy");
  auto key = std::make_shared<std::string>();
  auto n = std::make_shared<long long>(256), m = std::make_shared<long long>(20);
  auto seed = std::make_shared<std::uint32_t>(1);
  auto measures = std::make_shared<std::string>("pcf,discrepancy,mindist");
  auto bins = std::make_shared<long long>(100);
  auto out = std::make_shared<std::string>(outputRoot() + "/measure"), stem = std::make_shared<std::string>();
  cmd->add_option("-s,--sampler", *key, "Sampler key, e.g. jitter, gjitter:0.1, poisson")->required();
  cmd->add_option("-n,--points", *n, "Points per realization")->check(inBound(kPointsBound))->capture_default_str();
  cmd->add_option("-m,--realizations", *m, "Realizations M")->check(inBound(kRealizationsBound))->capture_default_str();
  cmd->add_option("--seed", *seed, "Seed of the counter-based random numbers")
      ->check(inBound(kSeedBound))
      ->capture_default_str();
  addMeasureOptions(cmd, measures, bins, "Comma-separated: pcf, discrepancy, mindist");
  cmd->get_option("--measures")->capture_default_str();
  addOutOption(cmd, out, "Output folder")->capture_default_str();
  cmd->add_option("--stem", *stem, "Output file name without extension (default: the sampler key, ':' as '_')")
      ->check(nonEmptyPath("the output stem"));
  return [=, &global] {
    SamplerRun run;
    run.spec = parseSamplerKey(*key);
    validatePointCount(run.spec, *n);
    checkPointsInMemory("measure", *n, *m);
    run.n = int(*n);
    run.seed = *seed;
    const MeasureOptions options = measureOptions(*measures, *bins, run.n);
    MeasureOutputs outputs;
    outputs.outDir = *out;
    outputs.stem = *stem;
    if (outputs.stem.empty())
      for (char c : run.spec.key) outputs.stem += c == ':' || c == '/' ? '_' : c;
    checkFileName("the output stem (--stem)", outputs.stem);
    outputs.label = run.spec.key;
    outputs.originKey = "sampler";
    outputs.origin = samplerJson(run);
    outputs.originComment = "sampler: " + run.spec.key + "  n: " + std::to_string(run.n) +
                            "  realizations: " + std::to_string(*m) + "  seed: " + std::to_string(run.seed);
    ensureWritableDir(outputs.outDir);
    return withContext(global, [&](vk::Context& ctx) {
      const PointSet points = samplePoints(ctx, run, int(*m));
      const MeasuresResult r = runMeasures(ctx, points, options, outputs.stem);
      writeMeasureOutputs(&ctx.info, outputs, r);
      return 0;
    });
  };
}

}  // namespace stochspec
