// stochspec merge: shard state files (spectrum, run, analyze, integrate, render, render sheets) → the outputs one run
// writes
// (docs/shards.md). No device is needed.
#include <cstdio>
#include <map>

#include "app/commands.h"
#include "app/options.h"
#include "app/plot_script.h"
#include "common/error.h"
#include "io/atomic_file.h"
#include "io/experiment.h"
#include "render/render_shards.h"
#include "samplers/cpu_samplers.h"
#include "shard/merge.h"
#include "shard/state_file.h"
#include "theory/jitter_theory.h"

namespace stochspec {

Command addMergeCommand(CLI::App& app, const GlobalOptions&) {
  CLI::App* cmd = app.add_subcommand("merge", "Merge shard state files (--shard i/n) into the outputs of one run");
  auto files = std::make_shared<std::vector<std::string>>();
  auto out = std::make_shared<std::string>(outputRoot() + "/merge");
  cmd->add_option("shards", *files, "Shard state files (<stem>.shard-i-of-n.state), in any order")
      ->required()
      ->check(nonEmptyPath("a shard file"));
  addOutOption(cmd, out, "Output folder")->capture_default_str();
  auto keepState = std::make_shared<bool>(false);
  cmd->add_flag("--keep-state", *keepState, "Also write <stem>.state, the merged accumulator state (fp64)");
  auto noPlot = std::make_shared<bool>(false);
  auto plotScript = std::make_shared<std::string>();
  cmd->add_flag("--no-plot", *noPlot, "Skip the plot of a merged experiment");
  addPlotScriptOption(cmd, plotScript);
  return [=] {
    const std::vector<std::filesystem::path> paths(files->begin(), files->end());
    const std::vector<MergedRun> runs = mergeShards(paths);  // everything read and checked before anything is written
    for (const MergedRun& merged : runs)
      if (*keepState && merged.payload == kEstimates)
        throw Error(Exit::usage, "--keep-state: " + merged.manifest["stem"].get<std::string>() +
                                     " is an integration, whose shards' estimates are its whole state already");
    for (const MergedRun& merged : runs)
      if (*keepState && (merged.payload == kWelfordImage || merged.payload == kWelfordSheet))
        throw Error(Exit::usage, "--keep-state: " + merged.manifest["stem"].get<std::string>() + " is a render" +
                                     (merged.payload == kWelfordSheet ? " sheet" : "") +
                                     ", whose merged state is not kept (its shards' states are)");
    ensureWritableDir(*out);
    std::vector<std::function<void()>> integrationPlots;
    std::vector<MergedSheet> sheets;  // plotted after every data file
    bool passed = true;
    // Per experiment (`run` shards): what its shards say of it, and its runs' experiment.json entries by stem.
    std::map<std::string, nlohmann::json> experiments;
    std::map<std::string, std::map<std::string, nlohmann::json>> experimentRuns;
    for (const MergedRun& merged : runs) {
      if (merged.payload == kEstimates) {
        if (auto plot = writeMergedIntegration(merged, *out, *noPlot, *plotScript)) integrationPlots.push_back(plot);
        continue;
      }
      if (merged.payload == kWelfordImage) {
        passed = writeMergedRender(merged, *out) && passed;
        continue;
      }
      if (merged.payload == kWelfordSheet) {
        sheets.push_back(writeMergedSheet(merged, *out));
        passed = sheets.back().passed && passed;
        continue;
      }
      const nlohmann::json& m = merged.manifest;
      const nlohmann::json& config = m["config"];
      SpectrumOptions options;
      options.k = config["k"];
      options.realizations = config["realizations"];
      options.precision = parsePrecision(config["precision"].get<std::string>());
      options.method = parseMethod(config.value("method", "direct"));
      options.tolerance = config.value("tolerance", options.tolerance);

      SpectrumResult result;
      result.state = merged.state;
      result.batch = m.value("batch", 0);
      result.method = parseMethod(m.value("method_used", "direct"));
      for (const auto& shard : merged.shards) {
        const nlohmann::json& timings = shard["timings"];
        if (timings.contains("gpu_ms"))
          for (const auto& [stage, ms] : timings["gpu_ms"].items()) result.gpuMs[stage] += ms.get<double>();
        if (timings.contains("wall_ms")) result.wallMs += timings["wall_ms"].get<double>();
      }
      SpectrumOutputs o;
      o.outDir = *out;
      o.stem = m["stem"];
      o.label = m["label"];
      o.gallery = m.value("gallery", false);
      o.rings = parseRingBinning(m.value("rings", "centred"));
      CheckResult check;
      if (m.contains("input")) {
        // analyze's shards: the merged statistics against the points themselves, read again from their files.
        const PointSet points = readInputPoints(m["input"]);
        if (crc32Of(0, points.xy.data(), points.xy.size() * sizeof(std::uint32_t)) != config["input_crc32"])
          throw Error(Exit::input, m["input"]["files"][0]["path"].get<std::string>() +
                                       ": the analyzed files changed since their shards read them");
        result.stats = finalizeAccumulator(merged.state, points.n);
        check = checkAgainstPoints(points, options, result);
        o.originKey = "input";
        o.origin = m["input"];
        o.originComment = inputComment(m["input"], options.k);
      } else {
        SamplerRun run;
        run.spec = parseSamplerKey(config["sampler"].get<std::string>());
        run.n = config["n"];
        run.seed = config["seed"];
        result.stats = finalizeAccumulator(merged.state, run.n);
        // Realization 0 from the CPU twin: the shards checked their device's points against it bit for bit.
        result.points = generatePoints(run, 0, 1);
        check = checkAgainstCpu(run, options, result);
        o.originKey = "sampler";
        o.origin = m["sampler"];
        o.originComment = samplerComment(run, options.realizations, options.k);
        o.extraColumns = radialTheoryColumns(run.spec, run.n, options.k);
      }
      if (!merged.shardsPassed) check.failures.push_back("a shard's own check failed (see shards)");
      check.passed = check.failures.empty();
      passed = passed && check.passed;
      o.extra = {{"shards", merged.shards}, {"layout", {{"parts", merged.shards.size()}}}};
      const nlohmann::json manifest = writeSpectrumOutputs({}, false, o, options, result, check);
      if (*keepState) {
        nlohmann::json state = m;
        state["kind"] = "merged";
        state["shards"] = merged.shards;
        writeStateFile(o.outDir / (o.stem + ".state"), {state, merged.state});
      }
      if (const nlohmann::json ex = m.value("experiment", nlohmann::json()); ex.is_object()) {
        experiments[ex["name"]] = ex;
        experimentRuns[ex["name"]][o.stem] = experimentRunJson(o.label, config["sampler"], o.stem, manifest);
      }
    }
    // An experiment whose every run was merged gets experiment.json and its plot, as an unsharded run.
    std::vector<nlohmann::json> plotted;
    for (const auto& [name, ex] : experiments) {
      nlohmann::json entries = nlohmann::json::array();
      for (const auto& stem : ex["stems"])
        if (experimentRuns[name].count(stem)) entries.push_back(experimentRuns[name].at(stem));
      if (entries.size() != ex["stems"].size()) {
        std::fprintf(stderr, "stochspec: %s: %zu of its %zu runs merged, so no experiment.json and no plot\n",
                     name.c_str(), entries.size(), ex["stems"].size());
        continue;
      }
      writeExperimentJson(*out, nullptr, name, ex["description"], entries);
      if (!*noPlot && (!plotScript->empty() || !ex["plot"]["script"].is_null())) plotted.push_back(ex);
    }
    if (!passed) return int(Exit::checkFailed);
    for (const auto& plot : integrationPlots) plot();
    for (const MergedSheet& sheet : sheets)
      if (!*noPlot && (!plotScript->empty() || !sheet.plot.empty()))
        runPlotScript(plotScript->empty() ? sheet.plot : std::filesystem::path(*plotScript), {sheet.summary.string()});
    for (const nlohmann::json& ex : plotted)  // after every data file, as a run plots
      plotExperiment(plotScript->empty() ? suitePlotScript(ex["plot"]["script"]) : std::filesystem::path(*plotScript),
                     ex["plot"]["title"], ex["name"], *out);
    return 0;
  };
}

}  // namespace stochspec
