// `stochspec view`: execs the viewer (stochspec-view, built beside this binary). GLFW links libX11, so the
// window lives in its own executable and no other verb loads an X library.
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>

#include "app/commands.h"
#include "common/error.h"

namespace stochspec {

Command addViewCommand(CLI::App& app, const GlobalOptions& global) {
  CLI::App* cmd =
      app.add_subcommand("view", "Watch spectra converge live in a window, or show saved EXRs (see `view --help`)");
  // Everything after the verb, --help included, is the viewer's to parse.
  cmd->set_help_flag();
  cmd->allow_extras();
  cmd->prefix_command();
  return [cmd, &global]() -> int {
    const std::filesystem::path viewer =
        std::filesystem::read_symlink("/proc/self/exe").parent_path() / "stochspec-view";
    std::vector<std::string> args = {viewer.string()};
    if (!global.device.empty()) args.insert(args.end(), {"--device", global.device});
    if (global.validate) args.push_back("--validate");
    for (const std::string& a : cmd->remaining()) args.push_back(a);
    std::vector<char*> argv;
    for (std::string& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    execv(viewer.c_str(), argv.data());
    throw Error(Exit::internal, "cannot run the viewer " + viewer.string() + ": " + std::strerror(errno));
  };
}

}  // namespace stochspec
