// stochspec: spectral statistics of stochastic sampling strategies on any Vulkan device.
#include <algorithm>
#include <cstdio>
#include <map>
#include <string>
#include <vector>

#include "app/commands.h"
#include "app/options.h"
#include "common/error.h"
#include "io/atomic_file.h"
#include "io/manifest.h"
#include "io/suite_data.h"

namespace {

const CLI::App* findVerb(const CLI::App& app, const std::string& name) {
  for (const CLI::App* sub : app.get_subcommands({}))
    if (sub->get_name() == name) return sub;
  return nullptr;
}

// Levenshtein distance, for "did you mean".
std::size_t editDistance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diagonal = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t above = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diagonal = above;
    }
  }
  return row[b.size()];
}

std::string unknownVerbMessage(const CLI::App& app, const std::string& word) {
  std::string verbs, closest;
  std::size_t best = 3;  // suggest only verbs within two edits
  for (const CLI::App* sub : app.get_subcommands({})) {
    verbs += (verbs.empty() ? "" : ", ") + sub->get_name();
    const std::size_t d = editDistance(word, sub->get_name());
    if (d < best) best = d, closest = sub->get_name();
  }
  return "unknown verb '" + word + "'" + (closest.empty() ? "" : "; did you mean '" + closest + "'?") +
         " (verbs: " + verbs + "; `stochspec help VERB` describes one)";
}

}  // namespace

int main(int argc, char** argv) {
  using namespace stochspec;
  installSignalCleanup();
  setCommandLine(argc, argv);
  CLI::App app{"stochspec " STOCHSPEC_VERSION ": spectral statistics of stochastic sampling (Subr & Kautz 2013)"};
  app.require_subcommand(1);
  app.footer("`stochspec help VERB` (or VERB --help) describes a verb; docs/cli.md lists them all.");
  GlobalOptions global;
  app.add_option("--device", global.device,
                 "Vulkan device: index or name substring (see `stochspec devices`), `all`, or a comma-separated list");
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
  add(addMergeCommand);
  add(addMeasureCommand);
  app.set_version_flag("--version", "stochspec " STOCHSPEC_VERSION "\ndata: " + suiteDataDir().string());
  // `stochspec help [VERB]`: the same text as --help.
  if (argc >= 2 && std::string(argv[1]) == "help") {
    if (argc == 2) {
      std::fputs(app.help().c_str(), stdout);
      return 0;
    }
    if (const CLI::App* sub = findVerb(app, argv[2])) {
      std::fputs(sub->help().c_str(), stdout);
      return 0;
    }
    std::fprintf(stderr, "stochspec: %s\n", unknownVerbMessage(app, argv[2]).c_str());
    return int(Exit::usage);
  }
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
    if (findVerb(app, arg) != nullptr) break;
    std::fprintf(stderr, "stochspec: %s\n", unknownVerbMessage(app, arg).c_str());
    return int(Exit::usage);
  }
  if (const std::optional<int> code = parseCommandLine(app, argc, argv)) return *code;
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
