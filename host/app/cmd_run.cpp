#include <cstdio>

#include "app/commands.h"
#include "app/options.h"
#include "app/plot_script.h"
#include "common/error.h"
#include "integrate/integrate_experiment.h"
#include "io/atomic_file.h"
#include "io/experiment.h"
#include "io/manifest.h"

namespace stochspec {

Command addRunCommand(CLI::App& app, const GlobalOptions& global) {
  CLI::App* cmd = app.add_subcommand("run", "Run an experiment file (the paper's figures live in experiments/)");
  auto file = std::make_shared<std::string>();
  auto out = std::make_shared<std::string>();
  auto noPlot = std::make_shared<bool>(false);
  auto plotScript = std::make_shared<std::string>();
  cmd->add_option("experiment", *file, "Experiment TOML")->required()->check(nonEmptyPath("the experiment file"));
  addOutOption(cmd, out, "Output folder (default " + outputRoot() + "/<name>)");
  cmd->add_flag("--no-plot", *noPlot, "Skip the experiment's plot script");
  addPlotScriptOption(cmd, plotScript);
  return [=, &global] {
    if (isHypothesesFile(*file)) return runHypothesesFile(global, *file, *out);
    Experiment ex = loadExperiment(*file);
    if (!plotScript->empty()) ex.plotScript = *plotScript;
    const std::filesystem::path outDir =
        out->empty() ? std::filesystem::path(outputRoot()) / ex.name : std::filesystem::path(*out);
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
    if (code != 0 || ex.plotScript.empty() || *noPlot) return code;
    const std::string png = (outDir / (ex.name + ".png")).string();
    runPlotScript(ex.plotScript, {png, outDir.string(), "--title", ex.plotTitle});
    std::fprintf(stderr, "stochspec: wrote %s\n", png.c_str());
    return 0;
  };
}

}  // namespace stochspec
