#include "common/limits.h"

#include <algorithm>

#include "common/error.h"

namespace stochspec {

std::string showBound(long long value) {
  for (int e = 16; e < 63; ++e)
    if (value == 1LL << e) return "2^" + std::to_string(e);
  long long p = 1;
  for (int e = 1; e <= 18; ++e) {
    p *= 10;  // 10^e ≤ 10^18 < 2^63
    if (e >= 4 && value == p) return "10^" + std::to_string(e);
  }
  if (value == 0xffffffffLL) return "2^32 - 1";
  return std::to_string(value);
}

std::string outOfBound(const IntBound& bound, const std::string& value, const std::string& name) {
  return (name.empty() ? std::string(bound.what) : name) + " must be in [" + showBound(bound.lo) + ", " +
         showBound(bound.hi) + "] (got " + value + ")";
}

long long checked(const IntBound& bound, long long value, const std::string& name) {
  if (value < bound.lo || value > bound.hi) throw Error(Exit::usage, outOfBound(bound, std::to_string(value), name));
  return value;
}

void checkFileName(const std::string& what, const std::string& name) {
  const bool control =
      std::any_of(name.begin(), name.end(), [](char c) { return static_cast<unsigned char>(c) < 0x20; });
  if (name.empty() || name == "." || name == ".." || name.find('/') != std::string::npos || control)
    throw Error(Exit::usage,
                what + " must be a plain file name (not empty, no '/', not '.' or '..'), got '" + name + "'");
}

void checkPointsInMemory(const std::string& what, long long n, long long m) {
  if (n > 0 && m > kMaxPointsInMemory / n)
    throw Error(Exit::usage, what + ": N × M = " + std::to_string(n) + " × " + std::to_string(m) +
                                 " points, more than the " + showBound(kMaxPointsInMemory) +
                                 " it holds in memory at once");
}

}  // namespace stochspec
