#include "app/plot_script.h"

#include <sys/wait.h>
#include <unistd.h>

#include <csignal>
#include <cstdlib>

#include "common/error.h"
#include "io/atomic_file.h"

namespace stochspec {
namespace {

std::string quoted(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

std::string pythonInterpreter() {
  if (const char* p = std::getenv("STOCHSPEC_PYTHON"); p && *p) return p;
  return access("/usr/bin/python3", X_OK) == 0 ? "/usr/bin/python3" : "python3";
}

}  // namespace

void runPlotScript(const std::filesystem::path& script, const std::vector<std::string>& args) {
  commitOutputs();  // the script reads the data files, and exit code 7 means that they are written
  std::string command = quoted(pythonInterpreter()) + " " + quoted(script.string());
  for (const std::string& a : args) command += " " + quoted(a);
  const int status = std::system(command.c_str());
  // Ctrl-C reaches the script too, while system() ignores it here: an interrupted run, not a failed plot.
  if (WIFSIGNALED(status) && WTERMSIG(status) == SIGINT) std::raise(SIGINT);
  if (status != 0 || !WIFEXITED(status) || WEXITSTATUS(status) != 0)
    throw Error(Exit::plot, "plot script failed (" + command + "); the data files are written");
}

}  // namespace stochspec
