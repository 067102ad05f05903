// A progress bar on stderr for runs longer than about two seconds; silent when stderr is not a terminal.
#pragma once

#include <chrono>
#include <string>

namespace stochspec {

class Progress {
 public:
  explicit Progress(std::string label);
  ~Progress();  // ends the line if a bar was drawn
  Progress(const Progress&) = delete;
  Progress& operator=(const Progress&) = delete;
  void update(int done, int total);

 private:
  std::string label_;
  std::chrono::steady_clock::time_point start_;
  bool enabled_, drawn_ = false;
};

}  // namespace stochspec
