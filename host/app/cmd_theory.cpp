// `stochspec theory FILE.toml`: the paper's second-order forms (eq 8–11) against the exact closed forms and, for
// Figure 4, against spectra measured on the device (host/theory/theory_experiment.h describes the files).
#include <Iex.h>
#include <ImfChannelList.h>
#include <ImfFrameBuffer.h>
#include <ImfHeader.h>
#include <ImfOutputFile.h>
#include <ImfStringAttribute.h>

#include <chrono>
#include <cstdio>

#include "app/commands.h"
#include "app/options.h"
#include "app/plot_script.h"
#include "app/progress.h"
#include "common/error.h"
#include "io/atomic_file.h"
#include "io/file_kind.h"
#include "io/manifest.h"
#include "io/toml_fields.h"
#include "spectrum/check.h"
#include "theory/theory_experiment.h"

namespace fs = std::filesystem;

namespace stochspec {
namespace {

const char* kConventions =
    "sigma is a fraction of the grid spacing 1/sqrt(N); the actual scale is s = sigma/sqrt(N) (Gaussian: standard "
    "deviation per axis; box: half-width per axis); x = 2 pi s |w|; S(w) = (1/N) sum_j exp(-2 pi i w.x_j); "
    "ratio = |<S'>| / |S_grid| on the aliases w = 0 mod sqrt(N); variance = N V(S), ring means over |w| in "
    "[r - 1/2, r + 1/2)";

std::vector<std::string> csvComments(const TheoryExperiment& ex, const std::string& device) {
  return {"stochspec " + std::string(STOCHSPEC_VERSION) + " (" + kGitCommit + ")",
          "experiment: " + ex.name + " (" + ex.kind + ")  " + ex.description, "device: " + device,
          "command: " + commandLine(), "conventions: " + std::string(kConventions)};
}

nlohmann::json baseManifest(const TheoryExperiment& ex) {
  return provenanceJson(
      nullptr,
      {{"experiment", {{"name", ex.name}, {"kind", ex.kind}, {"description", ex.description}, {"file", ex.file}}},
       {"conventions", kConventions}});
}

// A float EXR of `width`×`height` pixels holding the named channels (row-major, one value per pixel).
void writeHeatmapExr(const fs::path& path, int width, int height,
                     const std::vector<std::pair<std::string, std::vector<float>>>& channels, const std::string& note) {
  AtomicFile file(path);
  try {
    Imf::Header header(width, height);
    header.compression() = Imf::ZIP_COMPRESSION;
    header.insert("stochspec.layout", Imf::StringAttribute(note));
    Imf::FrameBuffer frame;
    for (const auto& [name, pixels] : channels) {
      header.channels().insert(name, Imf::Channel(Imf::FLOAT));
      frame.insert(name, Imf::Slice::Make(Imf::FLOAT, pixels.data(), header.dataWindow()));
    }
    Imf::OutputFile out(file.tempPath().c_str(), header);
    out.setFrameBuffer(frame);
    out.writePixels(height);
  } catch (const Iex::BaseExc& e) {
    throw Error(Exit::output, "cannot write " + path.string() + ": " + e.what());
  }
  file.commit();
}

int runFig4(vk::Context& ctx, const TheoryExperiment& ex, const fs::path& outDir) {
  const auto start = std::chrono::steady_clock::now();
  std::vector<Fig4Ring> rings;
  nlohmann::json runs = nlohmann::json::array();
  bool passed = true;
  for (double sigma : ex.sigmas) {
    SamplerRun run{parseSamplerKey(fig4Key(ex, sigma)), ex.n, ex.seed};
    SpectrumOptions options;
    options.k = ex.k;
    options.realizations = ex.realizations;
    Progress progress(run.spec.key);
    options.progress = [&progress](int done, int total) { progress.update(done, total); };
    const SpectrumResult result = computeSpectrum(ctx, run, options);
    const CheckResult check = checkAgainstCpu(run, options, result);
    passed = passed && check.passed;
    const std::vector<Fig4Ring> these = fig4Rings(result.stats, *jitterModel(run.spec, run.n), sigma);
    rings.insert(rings.end(), these.begin(), these.end());
    runs.push_back({{"sampler", run.spec.key},
                    {"spectrum_ms_per_realization", result.spectrumMs() / ex.realizations},
                    {"check",
                     {{"passed", check.passed},
                      {"frequencies", check.frequencies},
                      {"mean_max_abs_error", check.meanMaxError},
                      {"variance_max_rel_error", check.varianceMaxError},
                      {"failures", check.failures}}}});
  }

  const std::string device = ctx.info.name + " (" + ctx.info.driver + " " + ctx.info.driverInfo + ")";
  const bool box = ex.sampler == "bjitter";
  std::vector<std::string> comments = csvComments(ex, device);
  comments.push_back(std::string("paper_equations: ") + (box ? "10,11" : "8,9"));
  writeTextFile(outDir / "fig4.csv", fig4Csv(rings, comments));
  const int width = ex.k / 2 - 1, height = int(ex.sigmas.size());
  std::vector<std::pair<std::string, std::vector<float>>> channels = {
      {"ratio.exact", {}},    {"ratio.paper", {}},    {"ratio.measured", {}},   {"ratio.exact_aliases", {}},
      {"variance.exact", {}}, {"variance.paper", {}}, {"variance.measured", {}}};
  for (const Fig4Ring& r : rings) {
    const double values[] = {r.ratioExact,    r.ratioPaper,    r.ratioMeasured,   r.ratioExactAliases,
                             r.varianceExact, r.variancePaper, r.varianceMeasured};
    for (std::size_t c = 0; c < channels.size(); ++c) channels[c].second.push_back(float(values[c]));
  }
  writeHeatmapExr(outDir / "fig4.exr", width, height, channels,
                  "pixel (x, y): ring radius x + 1, sigma = sigmas[y] of fig4.json; ratio.measured and "
                  "ratio.exact_aliases are NaN where a ring holds no alias");

  nlohmann::json manifest = baseManifest(ex);
  manifest["device"] = deviceJson(ctx.info);
  manifest["config"] = {{"n", ex.n},
                        {"k", ex.k},
                        {"realizations", ex.realizations},
                        {"seed", ex.seed},
                        {"sampler", ex.sampler},
                        {"sigmas", ex.sigmas},
                        {"precision", precisionName(SpectrumOptions{}.precision)}};
  manifest["paper_equations"] = {{"ratio", box ? 10 : 8}, {"variance", box ? 11 : 9}};
  manifest["runs"] = runs;
  manifest["check"] = {{"passed", passed}};
  manifest["wall_s"] = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  manifest["outputs"] = {{"csv", "fig4.csv"}, {"exr", "fig4.exr"}};
  writeJsonFile(outDir / "fig4.json", manifest);
  std::fprintf(stderr, "stochspec: fig4: %zu σ × %d realizations on %s in %.1f s; checks %s\n", ex.sigmas.size(),
               ex.realizations, ctx.info.name.c_str(), manifest["wall_s"].get<double>(), passed ? "passed" : "FAILED");
  return passed ? 0 : int(Exit::checkFailed);
}

int runFig11(const TheoryExperiment& ex, const fs::path& outDir) {
  const std::string device = "none (closed forms on the host)";
  writeTextFile(outDir / "fig11.csv", fig11Csv(fig11Points(ex), csvComments(ex, device)));
  nlohmann::json manifest = baseManifest(ex);
  manifest["device"] = device;
  manifest["config"] = {{"n", ex.n}, {"sigmas", ex.sigmas}, {"omega_max", ex.omegaMax}, {"samples", ex.samples}};
  manifest["outputs"] = {{"csv", "fig11.csv"}};
  writeJsonFile(outDir / "fig11.json", manifest);
  return 0;
}

int runDepartures(const TheoryExperiment& ex, const fs::path& outDir) {
  const std::string device = "none (closed forms on the host)";
  const std::vector<Departure> table = departureTable(ex.thresholds);
  const std::string markdown = departuresMarkdown(table, ex.thresholds);
  writeTextFile(outDir / "departures.csv", departuresCsv(table, csvComments(ex, device)));
  writeTextFile(outDir / "departures.md",
                "# Where the paper's second-order forms stop holding\n\n"
                "Written by `" +
                    commandLine() + "` (stochspec " + STOCHSPEC_VERSION + ", " + kGitCommit +
                    "). The smallest x = 2π·σ·|ω| at which each form departs from the exact one by more than the "
                    "threshold, relative to the exact value; σ is the actual scale (the key's σ divided by √N).\n\n" +
                    markdown);
  nlohmann::json manifest = baseManifest(ex);
  manifest["device"] = device;
  manifest["config"] = {{"thresholds", ex.thresholds}};
  manifest["outputs"] = {{"csv", "departures.csv"}, {"markdown", "departures.md"}};
  writeJsonFile(outDir / "departures.json", manifest);
  std::fputs(markdown.c_str(), stdout);
  return 0;
}

}  // namespace

int runTheoryFile(const GlobalOptions& global, const FileOptions& options) {
  TheoryExperiment ex = loadTheoryExperiment(options.file);
  if (!options.plotScript.empty()) ex.plotScript = options.plotScript;
  const fs::path outDir = options.out.empty() ? fs::path(outputRoot()) / "theory" / ex.name : fs::path(options.out);
  ensureWritableDir(outDir);
  int code = 0;
  if (ex.kind == "fig4")
    code = withContext(global, [&](vk::Context& ctx) { return runFig4(ctx, ex, outDir); });
  else if (ex.kind == "fig11")
    code = runFig11(ex, outDir);
  else
    code = runDepartures(ex, outDir);
  if (code != 0 || ex.plotScript.empty() || options.noPlot) return code;
  const std::string png = (outDir / (ex.name + ".png")).string();
  runPlotScript(ex.plotScript, {ex.kind, png, outDir.string(), "--title", ex.plotTitle});
  std::fprintf(stderr, "stochspec: wrote %s\n", png.c_str());
  return 0;
}

Command addTheoryCommand(CLI::App& app, const GlobalOptions& global) {
  CLI::App* cmd = app.add_subcommand(
      "theory",
      "The paper's eq 8-11 against exact closed forms and measurement (experiments/fig4.toml, fig11, "
      "departures)");
  auto options = std::make_shared<FileOptions>();
  cmd->add_option("experiment", options->file, "Theory experiment TOML (kind = fig4, fig11 or departures)")
      ->required()
      ->check(nonEmptyPath("the experiment file"));
  addOutOption(cmd, std::shared_ptr<std::string>(options, &options->out),
               "Output folder (default " + outputRoot() + "/theory/<name>)");
  cmd->add_flag("--no-plot", options->noPlot, "Skip the experiment's plot script");
  addPlotScriptOption(cmd, std::shared_ptr<std::string>(options, &options->plotScript));
  return [=, &global] {
    requireVerb(options->file, parseExperimentFile(options->file), "theory");
    return runTheoryFile(global, *options);
  };
}

}  // namespace stochspec
