// `stochspec analyze FILE…`: the spectrum of the user's own point sets, written like `spectrum`'s, run as a
// spectrum job (shards, splits, checkpoints and device lists as spectrum's; docs/shards.md).
#include <algorithm>

#include "app/commands.h"
#include "app/options.h"
#include "app/progress.h"
#include "common/error.h"
#include "io/atomic_file.h"
#include "io/experiment.h"
#include "io/points_file.h"
#include "measures/measure_files.h"
#include "shard/state_file.h"

namespace stochspec {

nlohmann::json inputJson(const std::vector<std::filesystem::path>& paths, const std::vector<PointFormat>& formats,
                         PointFormat requested, bool wrap, const PointSet& points) {
  nlohmann::json files = nlohmann::json::array();
  for (std::size_t i = 0; i < paths.size(); ++i)
    files.push_back({{"path", paths[i].string()}, {"format", pointFormatName(formats[i])}});
  return {{"files", files},
          {"format", pointFormatName(requested)},
          {"n", points.n},
          {"realizations", points.realizations},
          {"wrap", wrap},
          {"crc32", crc32Of(0, points.xy.data(), points.xy.size() * sizeof(std::uint32_t))},
          {"fixed_point",
           "u = floor(x 2^32); coordinates outside [0, 1) " + std::string(wrap ? "taken modulo 1" : "rejected")}};
}

std::string inputComment(const nlohmann::json& input, int k) {
  std::string names;
  for (const auto& f : input["files"])
    names += (names.empty() ? "" : ", ") + f["path"].get<std::string>() + " (" + f["format"].get<std::string>() + ")";
  return "input: " + names + "  n: " + std::to_string(input["n"].get<int>()) +
         "  realizations: " + std::to_string(input["realizations"].get<int>()) + "  k: " + std::to_string(k) +
         "  wrap: " + (input["wrap"].get<bool>() ? "yes" : "no");
}

PointSet readInputPoints(const nlohmann::json& input) {
  std::vector<std::filesystem::path> paths;
  for (const auto& f : input.at("files")) paths.push_back(f.at("path").get<std::string>());
  return readPoints(paths, parsePointFormat(input.at("format").get<std::string>()),
                    input.at("wrap").get<bool>() ? WrapPolicy::wrap : WrapPolicy::reject);
}

Command addAnalyzeCommand(CLI::App& app, const GlobalOptions& global) {
  CLI::App* cmd = app.add_subcommand("analyze", "Spectral statistics of your own point sets (UTK, PSA, pbrt files)");
  auto files = std::make_shared<std::vector<std::string>>();
  auto k = std::make_shared<long long>(512);
  auto format = std::make_shared<std::string>("auto");
  auto wrap = std::make_shared<bool>(false);
  auto out = std::make_shared<std::string>(outputRoot() + "/analyze"), stem = std::make_shared<std::string>();
  cmd->add_option("files", *files,
                  "Point files (utk, utk-bin, psa, raw, npy, csv; - reads standard input); their realizations are "
                  "analyzed together (all of the same N)")
      ->required()
      ->check(nonEmptyPath("a point file name"));
  cmd->add_option("-r,--resolution", *k, "Frequency grid K×K (even)")
      ->check(inBound(kGridBound))
      ->capture_default_str();
  cmd->add_option(
         "--format", *format,
         "auto (from the extension; - by its content), utk, utk-bin, psa, raw (float32 pairs: PSA .rps, pbrt), npy "
         "(numpy.save of (N, 2) or (M, N, 2) float64/float32) or csv (x,y lines)")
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
  auto shard = std::make_shared<ShardOptions>();
  addShardOptions(cmd, shard);
  return [=, &global] {
    validateGrid(*k, 1);
    SpectrumOptions methodOnly;
    applyMethodOptions(*method, methodOnly);
    const PointFormat requested = parsePointFormat(*format);
    const std::vector<std::filesystem::path> paths(files->begin(), files->end());
    SpectrumJob job;
    job.rings = parseRingBinning(*rings);
    job.outDir = *out;
    job.stem = stem->empty() ? (paths.front() == "-" ? "stdin" : paths.front().stem().string()) : *stem;
    checkFileName("the output stem (--stem)", job.stem);
    job.label = job.stem;

    // Everything is read and validated before the device is touched; every shard reads every file, so that all
    // of them number the realizations alike and carry the same fingerprint of the points.
    std::vector<PointFormat> formats;
    const PointSet points = readPoints(paths, requested, *wrap ? WrapPolicy::wrap : WrapPolicy::reject, &formats);
    validateGrid(*k, points.realizations);
    const bool measured = !measures->empty();
    const MeasureOptions measureOpts = measured ? measureOptions(*measures, *bins, points.n) : MeasureOptions{};
    job.points = &points;
    job.input = inputJson(paths, formats, requested, *wrap, points);
    job.options.k = int(*k);
    job.options.realizations = points.realizations;
    job.options.method = methodOnly.method, job.options.tolerance = methodOnly.tolerance;
    applyShardOptions(*shard, global, job);
    if (job.shard.given && std::count(paths.begin(), paths.end(), std::filesystem::path("-")))
      throw Error(Exit::usage, "-: standard input cannot be sharded (merge reads the point files again)");
    if (measured && job.shard.given)
      throw Error(Exit::usage, "--measures: not with --shard (measures are not sharded; run them without --shard)");
    ensureWritableDir(job.outDir);
    return withContexts(global, [&](const std::vector<vk::Context*>& devices) {
      const nlohmann::json manifest = runSpectrumJob(devices, job);
      if (measured) {
        vk::Context& ctx = *devices.front();
        const MeasuresResult r = runMeasures(ctx, points, measureOpts, job.stem);
        writeMeasureOutputs(
            &ctx.info, {job.outDir, job.stem, job.label, "input", job.input, inputComment(job.input, job.options.k)},
            r);
      }
      return manifest["check"]["passed"].get<bool>() ? 0 : int(Exit::checkFailed);
    });
  };
}

}  // namespace stochspec
