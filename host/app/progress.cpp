#include "app/progress.h"

#include <unistd.h>

#include <cstdio>

namespace stochspec {

Progress::Progress(std::string label)
    : label_(std::move(label)), start_(std::chrono::steady_clock::now()), enabled_(isatty(STDERR_FILENO) != 0) {}

Progress::~Progress() {
  if (drawn_) std::fputc('\n', stderr);
}

void Progress::update(int done, int total) {
  if (!enabled_) return;
  const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  if (elapsed < 2.0 && !drawn_) return;
  const int width = 30, filled = total > 0 ? width * done / total : width;
  const double eta = done > 0 ? elapsed * (total - done) / done : 0;
  std::fprintf(stderr, "\r%s [%.*s%*s] %d/%d  %.0fs left ", label_.c_str(), filled, "##############################",
               width - filled, "", done, total, eta);
  std::fflush(stderr);
  drawn_ = true;
}

}  // namespace stochspec
