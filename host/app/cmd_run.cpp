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
#include "measures/measure_files.h"
#include "samplers/gpu_samplers.h"

namespace stochspec {

nlohmann::json experimentJson(const Experiment& ex) {
  nlohmann::json stems = nlohmann::json::array();
  for (const ExperimentRun& r : ex.runs) stems.push_back(r.stem);
  const std::string name = suitePlotScriptName(ex.plotScript);
  return {
      {"name", ex.name},
      {"description", ex.description},
      {"stems", stems},
      {"plot", {{"script", name.empty() ? nlohmann::json(nullptr) : nlohmann::json(name)}, {"title", ex.plotTitle}}}};
}

nlohmann::json experimentRunJson(const std::string& label, const std::string& key, const std::string& stem,
                                 const nlohmann::json& manifest) {
  return {{"label", label},
          {"sampler", key},
          {"manifest", stem + ".json"},
          {"spectrum_ms_per_realization", manifest["timings"]["spectrum_ms_per_realization"]},
          {"check_passed", manifest["check"]["passed"]}};
}

void writeExperimentJson(const std::filesystem::path& outDir, const vk::DeviceInfo* device, const std::string& name,
                         const std::string& description, const nlohmann::json& runs) {
  writeJsonFile(outDir / "experiment.json",
                provenanceJson(device, {{"experiment", name}, {"description", description}, {"runs", runs}}));
}

void plotExperiment(const std::filesystem::path& script, const std::string& title, const std::string& name,
                    const std::filesystem::path& outDir) {
  const std::string png = (outDir / (name + ".png")).string();
  runPlotScript(script, {png, outDir.string(), "--title", title});
  std::fprintf(stderr, "stochspec: wrote %s\n", png.c_str());
}

int runSpectrumListFile(const GlobalOptions& global, const FileOptions& options, const ShardOptions& shard,
                        const MethodOptions& method) {
  Experiment ex = loadExperiment(options.file);
  if (!options.plotScript.empty()) ex.plotScript = options.plotScript;
  const std::filesystem::path outDir =
      options.out.empty() ? std::filesystem::path(outputRoot()) / ex.name : std::filesystem::path(options.out);
  std::vector<SpectrumJob> jobs;
  for (const ExperimentRun& r : ex.runs) {
    SpectrumJob job;
    job.run = r.sampler;
    job.options.k = ex.k;
    job.options.realizations = r.realizations;
    applyMethodOptions(method, job.options);
    job.outDir = outDir;
    job.stem = r.stem;
    job.label = r.label;
    job.gallery = ex.gallery;
    job.experiment = experimentJson(ex);
    applyShardOptions(shard, global, job);
    jobs.push_back(job);
  }
  const bool sharded = jobs.front().shard.given;
  for (const ExperimentRun& r : ex.runs)
    if (r.measures && sharded)
      throw Error(Exit::usage,
                  "--shard: " + options.file + " asks for measures, which are not sharded; run them without --shard");
  ensureWritableDir(outDir);
  int code = withContexts(global, [&](const std::vector<vk::Context*>& devices) {
    nlohmann::json runs = nlohmann::json::array();
    bool passed = true;
    for (std::size_t i = 0; i < jobs.size(); ++i) {
      const SpectrumJob& job = jobs[i];
      nlohmann::json manifest = runSpectrumJob(devices, job);
      passed = passed && manifest["check"]["passed"].get<bool>();
      if (sharded) continue;  // a shard's state file is its manifest; merge writes the run's
      runs.push_back(experimentRunJson(job.label, job.run.spec.key, job.stem, manifest));
      if (const ExperimentRun& r = ex.runs[i]; r.measures) {
        // The measures of the same points, from the first device (the sampler stage gives every device the same).
        vk::Context& ctx = *devices.front();
        MeasureOptions mo;
        mo.measures = r.measures;
        mo.bins = r.pcfBins;
        const PointSet points = samplePoints(ctx, job.run, job.options.realizations);
        const MeasuresResult res = runMeasures(ctx, points, mo, job.stem);
        writeMeasureOutputs(&ctx.info,
                            {outDir, job.stem, job.label, "sampler", samplerJson(job.run),
                             samplerComment(job.run, job.options.realizations, job.options.k)},
                            res);
        runs.back()["measures_manifest"] = job.stem + ".measures.json";
      }
    }
    if (sharded) return passed ? 0 : int(Exit::checkFailed);
    writeExperimentJson(outDir, &devices.front()->info, ex.name, ex.description, runs);
    return passed ? 0 : int(Exit::checkFailed);
  });
  if (code != 0 || sharded || ex.plotScript.empty() || options.noPlot) return code;
  plotExperiment(ex.plotScript, ex.plotTitle, ex.name, outDir);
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
  auto shard = std::make_shared<ShardOptions>();
  const std::vector<CLI::Option*> shardFlags = addShardOptions(cmd, shard);
  auto method = std::make_shared<MethodOptions>();
  const std::vector<CLI::Option*> methodFlags = addMethodOptions(cmd, method);
  return [=, &global] {
    const FileKind kind = classifyFile(options->file, parseExperimentFile(options->file));
    // An integration file shards and checkpoints its estimates, which are its whole state, a scene its estimates
    // per pixel and a sheet every render's, whose shards' states are kept (none takes --keep-state).
    const auto fileTakes = [&](const CLI::Option* o) {
      return (kind == FileKind::integration || kind == FileKind::scene || kind == FileKind::sheet) &&
             o->get_name() != "--keep-state";
    };
    if (kind != FileKind::spectrumList)
      for (const CLI::Option* o : shardFlags)
        if (o->count() > 0 && !fileTakes(o))
          throw Error(Exit::usage, o->get_name() + " applies to spectrum lists" +
                                       (kind == FileKind::integration ? " (integration files take all but --keep-state)"
                                        : kind == FileKind::scene     ? " (scene files take all but --keep-state)"
                                        : kind == FileKind::sheet     ? " (render sheets take all but --keep-state)"
                                                                      : " only") +
                                       "; " + options->file + " is " + fileKindName(kind));
    if (kind != FileKind::spectrumList && kind != FileKind::theory)
      for (const CLI::Option* o : methodFlags)
        if (o->count() > 0)
          throw Error(Exit::usage, o->get_name() + " applies to spectrum lists and theory files only; " +
                                       options->file + " is " + fileKindName(kind));
    bool methodGiven = false;
    for (const CLI::Option* o : methodFlags) methodGiven = methodGiven || o->count() > 0;
    switch (kind) {
      case FileKind::spectrumList:
        return runSpectrumListFile(global, *options, *shard, *method);
      case FileKind::theory:
        return runTheoryFile(global, *options, *method, methodGiven);
      case FileKind::integration:
        return runIntegrationFile(global, *options, *shard);
      case FileKind::sheet:
        return runSheetFile(global, *options, *shard);
      case FileKind::scene:
        return runSceneFile(global, *options, *shard);
    }
    return int(Exit::internal);
  };
}

}  // namespace stochspec
