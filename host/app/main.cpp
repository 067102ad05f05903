// stochspec: spectral statistics of stochastic sampling strategies on any Vulkan device.
#include <cstdio>
#include <map>
#include <string>

#include "app/commands.h"
#include "common/error.h"
#include "io/atomic_file.h"
#include "io/manifest.h"

int main(int argc, char** argv) {
  using namespace stochspec;
  installSignalCleanup();
  setCommandLine(argc, argv);
  CLI::App app{"stochspec " STOCHSPEC_VERSION ": spectral statistics of stochastic sampling (Subr & Kautz 2013)"};
  app.require_subcommand(1);
  GlobalOptions global;
  app.add_option("--device", global.device, "Vulkan device: index or name substring (see `stochspec devices`)");
  app.add_flag("--validate", global.validate, "Enable the Vulkan validation layer (also STOCHSPEC_VALIDATION=1)");
  std::map<const CLI::App*, Command> commands;
  auto add = [&](Command (*make)(CLI::App&, const GlobalOptions&)) {
    Command c = make(app, global);
    commands[app.get_subcommands({}).back()] = c;
  };
  add(addDevicesCommand);
  add(addSpectrumCommand);
  add(addRunCommand);
  add(addBenchCommand);
  add(addAnalyzeCommand);
  add(addPointsCommand);
  add(addTheoryCommand);
  add(addIntegrateCommand);
  add(addRenderCommand);
  add(addViewCommand);
  // CLI11 would only say "A subcommand is required" for a misspelt verb: the first word that is neither an option
  // nor --device's value must be one.
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "--device") {
      ++i;
      continue;
    }
    if (!arg.empty() && arg[0] == '-') continue;
    std::string verbs;
    bool known = false;
    for (const CLI::App* sub : app.get_subcommands({})) {
      known = known || sub->get_name() == arg;
      verbs += (verbs.empty() ? "" : ", ") + sub->get_name();
    }
    if (known) break;
    std::fprintf(stderr, "stochspec: unknown verb '%s' (verbs: %s)\n", arg.c_str(), verbs.c_str());
    return int(Exit::usage);
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return app.exit(e);
    std::fprintf(stderr, "stochspec: %s\n", e.what());
    return int(Exit::usage);
  }
  try {
    for (const auto& [sub, run] : commands)
      if (sub->parsed()) {
        OutputSet outputs;  // what the verb writes appears when it is done, all of it, or not at all
        const int code = run();
        // A failed check keeps its outputs: the manifests say what failed.
        if (code == int(Exit::ok) || code == int(Exit::checkFailed)) commitOutputs();
        return code;
      }
  } catch (const Error& e) {
    std::fprintf(stderr, "stochspec: %s\n", e.what());
    return int(e.code());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "stochspec: internal error: %s\n", e.what());
    return int(Exit::internal);
  }
  return int(Exit::internal);
}
