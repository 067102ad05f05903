// stochspec merge: shard state files → the outputs one run writes (docs/shards.md). No device is needed.
#include <cstdio>

#include "app/commands.h"
#include "app/options.h"
#include "common/error.h"
#include "io/atomic_file.h"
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
  return [=] {
    const std::vector<std::filesystem::path> paths(files->begin(), files->end());
    const std::vector<MergedRun> runs = mergeShards(paths);  // everything read and checked before anything is written
    ensureWritableDir(*out);
    bool passed = true;
    for (const MergedRun& merged : runs) {
      const nlohmann::json& m = merged.manifest;
      const nlohmann::json& config = m["config"];
      SamplerRun run;
      run.spec = parseSamplerKey(config["sampler"].get<std::string>());
      run.n = config["n"];
      run.seed = config["seed"];
      SpectrumOptions options;
      options.k = config["k"];
      options.realizations = config["realizations"];
      options.precision = parsePrecision(config["precision"].get<std::string>());

      SpectrumResult result;
      result.state = merged.state;
      result.stats = finalizeAccumulator(merged.state, run.n);
      result.batch = m.value("batch", 0);
      for (const auto& shard : merged.shards) {
        const nlohmann::json& timings = shard["timings"];
        if (timings.contains("gpu_ms"))
          for (const auto& [stage, ms] : timings["gpu_ms"].items()) result.gpuMs[stage] += ms.get<double>();
        if (timings.contains("wall_ms")) result.wallMs += timings["wall_ms"].get<double>();
      }
      // Realization 0 from the CPU twin: the shards checked their device's points against it bit for bit.
      result.points = generatePoints(run, 0, 1);
      CheckResult check = checkAgainstCpu(run, options, result);
      if (!merged.shardsPassed) check.failures.push_back("a shard's own check failed (see shards)");
      check.passed = check.failures.empty();
      passed = passed && check.passed;

      SpectrumOutputs o;
      o.outDir = *out;
      o.stem = m["stem"];
      o.label = m["label"];
      o.gallery = m.value("gallery", false);
      o.originKey = "sampler";
      o.origin = m["sampler"];
      o.originComment = samplerComment(run, options.realizations, options.k);
      o.extraColumns = radialTheoryColumns(run.spec, run.n, options.k);
      o.extra = {{"shards", merged.shards}, {"layout", {{"parts", merged.shards.size()}}}};
      writeSpectrumOutputs({}, false, o, options, result, check);
      if (*keepState) {
        nlohmann::json state = m;
        state["kind"] = "merged";
        state["shards"] = merged.shards;
        writeStateFile(o.outDir / (o.stem + ".state"), {state, merged.state});
      }
    }
    return passed ? 0 : int(Exit::checkFailed);
  };
}

}  // namespace stochspec
