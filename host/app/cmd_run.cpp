#include <cstdio>

#include "app/commands.h"
#include "app/options.h"
#include "app/plot_script.h"
#include "common/error.h"
#include "io/atomic_file.h"
#include "io/experiment.h"
#include "io/file_kind.h"
#include "io/manifest.h"
#include "io/toml_fields.h"

namespace stochspec {

int runSpectrumListFile(const GlobalOptions& global, const FileOptions& options) {
  Experiment ex = loadExperiment(options.file);
  if (!options.plotScript.empty()) ex.plotScript = options.plotScript;
  const std::filesystem::path outDir =
      options.out.empty() ? std::filesystem::path(outputRoot()) / ex.name : std::filesystem::path(options.out);
  ensureWritableDir(outDir);
  int code = withContext(global, [&](vk::Context& ctx) {
    nlohmann::json runs = nlohmann::json::array();
    bool passed = true;
    for (const ExperimentRun& r : ex.runs) {
      SpectrumJob job;
      job.run = r.sampler;
      job.options.k = ex.k;
      job.options.realizations = r.realizations;
      job.outDir = outDir;
      job.stem = r.stem;
      job.label = r.label;
      job.gallery = ex.gallery;
      nlohmann::json manifest = runSpectrumJob(ctx, job);
      passed = passed && manifest["check"]["passed"].get<bool>();
      runs.push_back({{"label", r.label},
                      {"sampler", r.sampler.spec.key},
                      {"manifest", r.stem + ".json"},
                      {"spectrum_ms_per_realization", manifest["timings"]["spectrum_ms_per_realization"]},
                      {"check_passed", manifest["check"]["passed"]}});
    }
    writeJsonFile(
        outDir / "experiment.json",
        provenanceJson(&ctx.info, {{"experiment", ex.name}, {"description", ex.description}, {"runs", runs}}));
    return passed ? 0 : int(Exit::checkFailed);
  });
  if (code != 0 || ex.plotScript.empty() || options.noPlot) return code;
  const std::string png = (outDir / (ex.name + ".png")).string();
  runPlotScript(ex.plotScript, {png, outDir.string(), "--title", ex.plotTitle});
  std::fprintf(stderr, "stochspec: wrote %s\n", png.c_str());
  return 0;
}

Command addRunCommand(CLI::App& app, const GlobalOptions& global) {
  CLI::App* cmd = app.add_subcommand(
      "run", "Run any experiment or scene file by what it describes (the paper's figures live in experiments/)");
  auto options = std::make_shared<FileOptions>();
  cmd->add_option("experiment", options->file,
                  "Experiment or scene TOML: spectrum list, theory, integration, sheet, scene")
      ->required()
      ->check(nonEmptyPath("the experiment file"));
  addOutOption(cmd, std::shared_ptr<std::string>(options, &options->out),
               "Output folder (default " + outputRoot() + "/<name>)");
  cmd->add_flag("--no-plot", options->noPlot, "Skip the experiment's plot script");
  addPlotScriptOption(cmd, std::shared_ptr<std::string>(options, &options->plotScript));
  return [=, &global] {
    switch (classifyFile(options->file, parseExperimentFile(options->file))) {
      case FileKind::spectrumList:
        return runSpectrumListFile(global, *options);
      case FileKind::theory:
        return runTheoryFile(global, *options);
      case FileKind::integration:
        return runIntegrationFile(global, *options);
      case FileKind::sheet:
        return runSheetFile(global, *options);
      case FileKind::scene:
        return runSceneFile(global, *options);
    }
    return int(Exit::internal);
  };
}

}  // namespace stochspec
