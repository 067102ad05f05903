#include <cstdio>

#include "app/commands.h"
#include "app/options.h"
#include "app/plot_script.h"
#include "bench/bench.h"
#include "common/error.h"
#include "io/atomic_file.h"
#include "io/manifest.h"
#include "io/suite_data.h"

namespace stochspec {

Command addBenchCommand(CLI::App& app, const GlobalOptions& global) {
  CLI::App* cmd = app.add_subcommand("bench", "What accuracy costs in time: every precision mode on this device");
  auto quick = std::make_shared<bool>(false);
  auto out = std::make_shared<std::string>();
  auto json = std::make_shared<std::string>();
  auto reps = std::make_shared<int>(3);
  cmd->add_flag("--quick", *quick, "Reduced workloads (under a minute on lavapipe)");
  addOutOption(cmd, out, "Output folder (default " + outputRoot() + "/bench/<device>)");
  cmd->add_option("--json", *json, "Also write the JSON to FILE")->check(nonEmptyPath("the JSON file"));
  cmd->add_option("--repetitions", *reps, "Timed repetitions per row (median)")
      ->check(inBound({"the number of repetitions", 1, 1000}))
      ->capture_default_str();
  return [=, &global] {
    return withContext(global, [&](vk::Context& ctx) {
      const std::filesystem::path dir =
          out->empty() ? (std::filesystem::path(outputRoot()) / "bench") / deviceSlug(ctx.info.name)
                       : std::filesystem::path(*out);
      ensureWritableDir(dir);
      if (!json->empty())
        ensureWritableDir(
            std::filesystem::path(*json).parent_path().empty() ? "." : std::filesystem::path(*json).parent_path());
      BenchOptions options;
      options.quick = *quick;
      options.repetitions = *reps;
      const nlohmann::json result = runBench(ctx, options);
      writeJsonFile(dir / "bench.json", result);
      if (!json->empty()) writeJsonFile(*json, result);
      writeTextFile(dir / "bench.md", benchMarkdown(result));
      runPlotScript(suiteDataDir() / "bench" / "plot_pareto.py",
                    {(dir / "pareto.png").string(), (dir / "bench.json").string()});
      std::fprintf(stderr, "stochspec: wrote %s/bench.{json,md}, pareto.png\n", dir.string().c_str());
      return 0;
    });
  };
}

}  // namespace stochspec
