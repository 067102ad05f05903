// `stochspec analyze FILE…`: the spectrum of the user's own point sets, written like `spectrum`'s, run as a
// spectrum job (shards, splits, checkpoints and device lists as spectrum's; docs/shards.md).
#include <algorithm>
#include <cstdio>

#include "app/commands.h"
#include "app/options.h"
#include "app/plot_script.h"
#include "app/progress.h"
#include "common/error.h"
#include "io/atomic_file.h"
#include "io/experiment.h"
#include "io/points_file.h"
#include "io/suite_data.h"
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

namespace {

// The files of one spectrum: all of them (their realizations one point set's) or, with --each, one.
struct AnalyzeSet {
  std::vector<std::filesystem::path> paths;
  std::string stem;
  std::vector<PointFormat> formats;
  PointSet points;
};

std::string defaultStem(const std::filesystem::path& path) { return path == "-" ? "stdin" : path.stem().string(); }

}  // namespace

Command addAnalyzeCommand(CLI::App& app, const GlobalOptions& global) {
  CLI::App* cmd = app.add_subcommand("analyze", "Spectral statistics of your own point sets (UTK, PSA, pbrt files)");
  auto files = std::make_shared<std::vector<std::string>>();
  auto k = std::make_shared<long long>(512);
  auto format = std::make_shared<std::string>("auto");
  auto wrap = std::make_shared<bool>(false), each = std::make_shared<bool>(false);
  auto out = std::make_shared<std::string>(outputRoot() + "/analyze"), stem = std::make_shared<std::string>();
  cmd->add_option("files", *files,
                  "Point files (utk, utk-bin, psa, raw, npy, csv; - reads standard input); their realizations are "
                  "analyzed together as one point set's (all of the same N), or each file alone with --each")
      ->required()
      ->check(nonEmptyPath("a point file name"));
  cmd->add_flag("--each", *each,
                "One spectrum per file (a batch), each file's realizations its own M, outputs named by the file's "
                "stem");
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
  auto noPlot = std::make_shared<bool>(false);
  auto plotScript = std::make_shared<std::string>();
  cmd->add_flag("--no-plot", *noPlot, "Skip the report <stem>.png (periodogram, radial power, anisotropy)");
  addPlotScriptOption(cmd, plotScript);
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
    if (*each && !stem->empty())
      throw Error(Exit::usage, "--stem: not with --each (each file's outputs are named by its own stem)");
    if (*each && !shard->shard.empty())
      throw Error(Exit::usage,
                  "--shard: not with --each (shard one file's analyze at a time; merge writes one spectrum)");
    std::vector<AnalyzeSet> sets;
    if (*each)
      for (const auto& p : paths) sets.push_back({{p}, defaultStem(p), {}, {}});
    else
      sets.push_back({paths, stem->empty() ? defaultStem(paths.front()) : *stem, {}, {}});
    for (std::size_t i = 0; i < sets.size(); ++i) {
      checkFileName(*each ? "the output stem of " + sets[i].paths.front().string() : "the output stem (--stem)",
                    sets[i].stem);
      for (std::size_t j = 0; j < i; ++j)
        if (sets[j].stem == sets[i].stem)
          throw Error(Exit::usage, "--each: " + sets[j].paths.front().string() + " and " +
                                       sets[i].paths.front().string() + " would both write " + sets[i].stem +
                                       ".* (analyze them into different --out folders)");
    }

    // Everything is read and validated before the device is touched; every shard reads every file, so that all
    // of them number the realizations alike and carry the same fingerprint of the points.
    const bool measured = !measures->empty();
    std::vector<MeasureOptions> measureOpts;
    for (AnalyzeSet& s : sets) {
      s.points = readPoints(s.paths, requested, *wrap ? WrapPolicy::wrap : WrapPolicy::reject, &s.formats);
      validateGrid(*k, s.points.realizations);
      measureOpts.push_back(measured ? measureOptions(*measures, *bins, s.points.n) : MeasureOptions{});
    }
    std::vector<SpectrumJob> jobs;
    for (const AnalyzeSet& s : sets) {
      SpectrumJob job;
      job.rings = parseRingBinning(*rings);
      job.outDir = *out;
      job.stem = job.label = s.stem;
      job.points = &s.points;
      job.input = inputJson(s.paths, s.formats, requested, *wrap, s.points);
      job.input["files_as"] = *each ? "one point set per file (--each)" : "realizations of one point set";
      job.options.k = int(*k);
      job.options.realizations = s.points.realizations;
      job.options.method = methodOnly.method, job.options.tolerance = methodOnly.tolerance;
      job.options.upsampling = methodOnly.upsampling, job.options.costModel = methodOnly.costModel;
      applyShardOptions(*shard, global, job);
      // The report's inputs: realization 0's points and the three spectra as arrays (plot_gallery.py's files).
      job.gallery = !*noPlot && !job.shard.given;
      jobs.push_back(job);
    }
    const SpectrumJob& first = jobs.front();
    if (first.shard.given && std::count(paths.begin(), paths.end(), std::filesystem::path("-")))
      throw Error(Exit::usage, "-: standard input cannot be sharded (merge reads the point files again)");
    if (measured && first.shard.given)
      throw Error(Exit::usage, "--measures: not with --shard (measures are not sharded; run them without --shard)");
    if (paths.size() > 1)
      std::fprintf(stderr,
                   *each ? "stochspec: analyze: %zu files, one spectrum each (--each)\n"
                         : "stochspec: analyze: %zu files taken as realizations of one point set, M = %d in all "
                           "(--each gives one spectrum per file)\n",
                   paths.size(), sets.front().points.realizations);
    ensureWritableDir(first.outDir);
    const int code = withContexts(global, [&](const std::vector<vk::Context*>& devices) {
      bool passed = true;
      for (std::size_t i = 0; i < jobs.size(); ++i) {
        const SpectrumJob& job = jobs[i];
        const nlohmann::json manifest = runSpectrumJob(devices, job);
        passed = passed && manifest["check"]["passed"].get<bool>();
        if (!measured) continue;
        vk::Context& ctx = *devices.front();
        const MeasuresResult r = runMeasures(ctx, *job.points, measureOpts[i], job.stem);
        writeMeasureOutputs(
            &ctx.info, {job.outDir, job.stem, job.label, "input", job.input, inputComment(job.input, job.options.k)},
            r);
      }
      return passed ? 0 : int(Exit::checkFailed);
    });
    if (code != 0 || !first.gallery) return code;
    const std::filesystem::path script =
        plotScript->empty() ? suiteDataDir() / "experiments" / "plot_report.py" : std::filesystem::path(*plotScript);
    for (const SpectrumJob& job : jobs) {
      const std::string png = (job.outDir / (job.stem + ".png")).string();
      runPlotScript(script, {png, job.outDir.string(), job.stem});
      std::fprintf(stderr, "stochspec: wrote %s\n", png.c_str());
    }
    return 0;
  };
}

}  // namespace stochspec
