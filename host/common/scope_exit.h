// Runs a cleanup when the scope ends, normally or by an exception.
#pragma once

#include <functional>
#include <utility>

namespace stochspec {

class ScopeExit {
 public:
  explicit ScopeExit(std::function<void()> f) : f_(std::move(f)) {}
  ~ScopeExit() { f_(); }
  ScopeExit(const ScopeExit&) = delete;
  ScopeExit& operator=(const ScopeExit&) = delete;
  void dismiss() {
    f_ = [] {};
  }  // the work succeeded: nothing to undo

 private:
  std::function<void()> f_;
};

}  // namespace stochspec
