// `stochspec analyze FILE…`: the spectrum of the user's own point sets, written like `spectrum`'s.
#include "app/commands.h"
#include "app/options.h"
#include "app/progress.h"
#include "common/error.h"
#include "io/atomic_file.h"
#include "io/experiment.h"
#include "io/points_file.h"
#include "measures/measure_files.h"

namespace stochspec {

Command addAnalyzeCommand(CLI::App& app, const GlobalOptions& global) {
  CLI::App* cmd = app.add_subcommand("analyze", "Spectral statistics of your own point sets (UTK, PSA, pbrt files)");
  auto files = std::make_shared<std::vector<std::string>>();
  auto k = std::make_shared<long long>(512);
  auto format = std::make_shared<std::string>("auto");
  auto wrap = std::make_shared<bool>(false);
  auto out = std::make_shared<std::string>(outputRoot() + "/analyze"), stem = std::make_shared<std::string>();
  cmd->add_option("files", *files, "Point files; their realizations are analyzed together (all of the same N)")
      ->required()
      ->check(nonEmptyPath("a point file name"));
  cmd->add_option("-r,--resolution", *k, "Frequency grid K×K (even)")
      ->check(inBound(kGridBound))
      ->capture_default_str();
  cmd->add_option("--format", *format,
                  "auto (from the extension), utk, utk-bin, psa, or raw (float32 pairs: PSA .rps, pbrt)")
      ->capture_default_str();
  cmd->add_flag("--wrap", *wrap, "Take coordinates modulo 1 (1.0 → 0) instead of rejecting those outside [0, 1)");
  auto rings = std::make_shared<std::string>("centred");
  cmd->add_option("--rings", *rings, "Radial rings: centred [r-1/2, r+1/2) or psa [r, r+1)")->capture_default_str();
  addOutOption(cmd, out, "Output folder")->capture_default_str();
  auto measures = std::make_shared<std::string>();
  auto bins = std::make_shared<long long>(100);
  addMeasureOptions(cmd, measures, bins,
                    "Also the spatial measures, comma-separated: pcf, discrepancy, mindist (docs/measures.md)");
  cmd->add_option("--stem", *stem, "Output file name without extension (default: the first file's)")
      ->check(nonEmptyPath("the output stem"));
  auto method = std::make_shared<MethodOptions>();
  addMethodOptions(cmd, method);
  return [=, &global] {
    validateGrid(*k, 1);
    SpectrumOptions methodOnly;
    applyMethodOptions(*method, methodOnly);
    const PointFormat requested = parsePointFormat(*format);
    const std::vector<std::filesystem::path> paths(files->begin(), files->end());
    SpectrumOutputs outputs;
    outputs.rings = parseRingBinning(*rings);
    outputs.outDir = *out;
    outputs.stem = stem->empty() ? paths.front().stem().string() : *stem;
    checkFileName("the output stem (--stem)", outputs.stem);
    outputs.label = outputs.stem;

    // Everything is read and validated before the device is touched.
    std::vector<PointFormat> formats;
    const PointSet points = readPoints(paths, requested, *wrap ? WrapPolicy::wrap : WrapPolicy::reject, &formats);
    validateGrid(*k, points.realizations);
    const bool measured = !measures->empty();
    const MeasureOptions measureOpts = measured ? measureOptions(*measures, *bins, points.n) : MeasureOptions{};
    nlohmann::json inputs = nlohmann::json::array();
    std::string names;
    for (std::size_t i = 0; i < paths.size(); ++i) {
      inputs.push_back({{"path", paths[i].string()}, {"format", pointFormatName(formats[i])}});
      names += (i ? ", " : "") + paths[i].string() + " (" + pointFormatName(formats[i]) + ")";
    }
    outputs.originKey = "input";
    outputs.origin = {{"files", inputs},
                      {"n", points.n},
                      {"realizations", points.realizations},
                      {"wrap", *wrap},
                      {"fixed_point", "u = floor(x 2^32); coordinates outside [0, 1) " +
                                          std::string(*wrap ? "taken modulo 1" : "rejected")}};
    outputs.originComment = "input: " + names + "  n: " + std::to_string(points.n) +
                            "  realizations: " + std::to_string(points.realizations) + "  k: " + std::to_string(*k) +
                            "  wrap: " + (*wrap ? "yes" : "no");
    ensureWritableDir(outputs.outDir);
    return withContext(global, [&](vk::Context& ctx) {
      SpectrumOptions options;
      options.k = int(*k);
      options.realizations = points.realizations;
      options.method = methodOnly.method, options.tolerance = methodOnly.tolerance;
      Progress progress(outputs.stem);
      options.progress = [&progress](int done, int total) { progress.update(done, total); };
      const SpectrumResult result = computeSpectrumOfPoints(ctx, points, options);
      // A fixed seed: every analysis of the same points checks the same frequencies.
      const CheckResult check =
          checkStatistics(points, 1, options.k, result.stats,
                          checkTolerances(options.precision, result.method, options.tolerance, points.n, options.k));
      const nlohmann::json manifest = writeSpectrumOutputs({ctx.info}, ctx.timestamps, outputs, options, result, check);
      if (measured) {
        const MeasuresResult r = runMeasures(ctx, points, measureOpts, outputs.stem);
        writeMeasureOutputs(
            &ctx.info,
            {outputs.outDir, outputs.stem, outputs.label, outputs.originKey, outputs.origin, outputs.originComment}, r);
      }
      return manifest["check"]["passed"].get<bool>() ? 0 : int(Exit::checkFailed);
    });
  };
}

}  // namespace stochspec
