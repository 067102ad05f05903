// Errors that reach the user: one line `stochspec: [file:line: ]message` and a documented exit code.
#pragma once

#include <stdexcept>
#include <string>

namespace stochspec {

// Exit codes (documented in docs/cli.md, "Exit codes").
enum class Exit : int {
  ok = 0,
  internal = 1,     // a bug or an unexpected failure
  usage = 2,        // bad command line or bad value in an experiment
  input = 3,        // unreadable or malformed input file (TOML, points)
  output = 4,       // output folder or file cannot be written
  noDevice = 5,     // no usable Vulkan device / driver failure
  checkFailed = 6,  // a GPU result disagreed with its CPU reference
  plot = 7,         // the results were written but the plot script failed
  outOfMemory = 8,  // the device (or the driver's host memory) ran out of memory
};

class Error : public std::runtime_error {
 public:
  Error(Exit code, const std::string& message) : std::runtime_error(message), code_(code) {}
  Error(Exit code, const std::string& file, long line, const std::string& message)
      : std::runtime_error(file + ":" + std::to_string(line) + ": " + message), code_(code) {}
  Exit code() const { return code_; }

 private:
  Exit code_;
};

}  // namespace stochspec
