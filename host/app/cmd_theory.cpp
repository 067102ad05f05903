// `stochspec theory FILE.toml`: the paper's second-order forms (eq 8–11) against the exact closed forms and, for
// Figure 4, against spectra measured on the device (host/theory/theory_experiment.h describes the files).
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
#include "theory/theory_files.h"

namespace fs = std::filesystem;

namespace stochspec {
namespace {

nlohmann::json baseManifest(const TheoryExperiment& ex) {
  return provenanceJson(
      nullptr,
      {{"experiment", {{"name", ex.name}, {"kind", ex.kind}, {"description", ex.description}, {"file", ex.file}}},
       {"conventions", kTheoryConventions}});
}

// `method`: the spectrum algorithm and NUFFT tolerance of every measured spectrum (--method, --tolerance).
int runFig4(vk::Context& ctx, const TheoryExperiment& ex, const SpectrumOptions& method, const fs::path& outDir) {
  const auto start = std::chrono::steady_clock::now();
  std::vector<Fig4Ring> rings;
  nlohmann::json runs = nlohmann::json::array();
  bool passed = true;
  for (double sigma : ex.sigmas) {
    SamplerRun run{parseSamplerKey(fig4Key(ex, sigma)), ex.n, ex.seed};
    SpectrumOptions options;
    options.k = ex.k;
    options.realizations = ex.realizations;
    options.method = method.method, options.tolerance = method.tolerance;
    Progress progress(run.spec.key);
    options.progress = [&progress](int done, int total) { progress.update(done, total); };
    const SpectrumResult result = computeSpectrum(ctx, run, options);
    const CheckResult check = checkAgainstCpu(run, options, result);
    passed = passed && check.passed;
    const std::vector<Fig4Ring> these = fig4Rings(result.stats, *jitterModel(run.spec, run.n), sigma);
    rings.insert(rings.end(), these.begin(), these.end());
    runs.push_back({{"sampler", run.spec.key},
                    {"method", methodJson(options, result)},
                    {"spectrum_ms_per_realization", result.spectrumMs() / ex.realizations},
                    {"check", checkResultJson(check)}});
  }

  const PaperEquations eq = fig4PaperEquations(ex.sampler);
  std::vector<std::string> comments = theoryCsvComments(ex, deviceLine(ctx.info));
  comments.push_back("paper_equations: " + std::to_string(eq.ratio) + "," + std::to_string(eq.variance));
  writeTextFile(outDir / "fig4.csv", fig4Csv(rings, comments));
  writeFig4Exr(outDir / "fig4.exr", rings, ex.k, int(ex.sigmas.size()));

  nlohmann::json manifest = baseManifest(ex);
  manifest["device"] = deviceJson(ctx.info);
  manifest["config"] = {{"n", ex.n},
                        {"k", ex.k},
                        {"realizations", ex.realizations},
                        {"seed", ex.seed},
                        {"sampler", ex.sampler},
                        {"sigmas", ex.sigmas},
                        {"precision", precisionName(method.precision)},
                        {"method", methodName(method.method)},
                        {"tolerance", method.tolerance}};
  manifest["paper_equations"] = {{"ratio", eq.ratio}, {"variance", eq.variance}};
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
  writeTextFile(outDir / "fig11.csv", fig11Csv(fig11Points(ex), theoryCsvComments(ex, device)));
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
  writeTextFile(outDir / "departures.csv", departuresCsv(table, theoryCsvComments(ex, device)));
  writeTextFile(outDir / "departures.md", departuresReport(markdown));
  nlohmann::json manifest = baseManifest(ex);
  manifest["device"] = device;
  manifest["config"] = {{"thresholds", ex.thresholds}};
  manifest["outputs"] = {{"csv", "departures.csv"}, {"markdown", "departures.md"}};
  writeJsonFile(outDir / "departures.json", manifest);
  std::fputs(markdown.c_str(), stdout);
  return 0;
}

}  // namespace

int runTheoryFile(const GlobalOptions& global, const FileOptions& options, const MethodOptions& method,
                  bool methodGiven) {
  TheoryExperiment ex = loadTheoryExperiment(options.file);
  SpectrumOptions spectrum;
  applyMethodOptions(method, spectrum);
  if (methodGiven && ex.kind != "fig4")
    throw Error(Exit::usage, "--method, --tolerance: " + options.file + " is a " + ex.kind +
                                 " experiment, which computes no spectra (only fig4 measures them)");
  if (!options.plotScript.empty()) ex.plotScript = options.plotScript;
  const fs::path outDir = options.out.empty() ? fs::path(outputRoot()) / "theory" / ex.name : fs::path(options.out);
  ensureWritableDir(outDir);
  int code = 0;
  if (ex.kind == "fig4")
    code = withContext(global, [&](vk::Context& ctx) { return runFig4(ctx, ex, spectrum, outDir); });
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
  auto method = std::make_shared<MethodOptions>();
  addMethodOptions(cmd, method);
  return [=, &global] {
    requireVerb(options->file, parseExperimentFile(options->file), "theory");
    const bool methodGiven = cmd->count("--method") + cmd->count("--tolerance") > 0;
    return runTheoryFile(global, *options, *method, methodGiven);
  };
}

}  // namespace stochspec
