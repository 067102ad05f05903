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
  addOutOption(cmd, out,
               "Output folder (default " + outputRoot() + "/bench/<device>, -on-<host CPU> for a CPU device)");
  cmd->add_option("--json", *json, "Also write the JSON to FILE")->check(nonEmptyPath("the JSON file"));
  auto method = std::make_shared<std::string>("both");
  auto tolerances = std::make_shared<std::vector<double>>();
  cmd->add_option("--method", *method, "Families of rows: direct (the precision modes), nufft, or both")
      ->check(CLI::IsMember({"direct", "nufft", "both"}))
      ->capture_default_str();
  cmd->add_option("--tolerance", *tolerances,
                  "The NUFFT rows' eps, comma separated (fp32 for eps >= 1e-6, else fp64; default 1e-2,1e-4,1e-6 "
                  "and 1e-9,1e-12, none with --quick)")
      ->delimiter(',')
      ->check(CLI::Range(kNufftMinTolerance64, 0.1));
  auto upsamplings = std::make_shared<std::vector<std::string>>();
  cmd->add_option("--upsampling", *upsamplings,
                  "The NUFFT rows' fine grid nf/K, comma separated: 2, 1.25, auto (default auto, the built-in cost "
                  "model's choice; a row whose sigma does not reach its eps is listed as unsupported)")
      ->delimiter(',');
  cmd->add_option("--repetitions", *reps, "Timed repetitions per row (median)")
      ->check(inBound({"the number of repetitions", 1, 1000}))
      ->capture_default_str();
  return [=, &global] {
    if (*method == "direct" && !tolerances->empty())
      throw Error(Exit::usage, "--tolerance sets the NUFFT rows, which --method direct leaves out");
    if (*method == "direct" && !upsamplings->empty())
      throw Error(Exit::usage, "--upsampling sets the NUFFT rows, which --method direct leaves out");
    std::vector<Upsampling> sigmas;
    for (const std::string& u : *upsamplings) sigmas.push_back(parseUpsampling(u));
    if (*method == "nufft" && *quick && tolerances->empty())
      throw Error(Exit::usage, "--quick has no NUFFT rows unless --tolerance names them (e.g. --tolerance 1e-6)");
    return withContext(global, [&](vk::Context& ctx) {
      // A CPU device's speed is its host CPU's (lavapipe on a Xeon and on an EPYC are different benches).
      const std::string folder =
          deviceSlug(ctx.info.name) +
          (ctx.info.type == "cpu" ? "-on-" + deviceSlug(hostJson()["cpu"].get<std::string>()) : std::string());
      const std::filesystem::path dir =
          out->empty() ? (std::filesystem::path(outputRoot()) / "bench") / folder : std::filesystem::path(*out);
      ensureWritableDir(dir);
      if (!json->empty())
        ensureWritableDir(
            std::filesystem::path(*json).parent_path().empty() ? "." : std::filesystem::path(*json).parent_path());
      BenchOptions options;
      options.quick = *quick;
      options.repetitions = *reps;
      options.direct = *method != "nufft";
      options.nufft = *method != "direct";
      options.tolerances = *tolerances;
      if (!sigmas.empty()) options.upsamplings = sigmas;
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
