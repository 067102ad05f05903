// Sample sets as the GPU stores them: fixed-point coordinates u = floor(x·2³²) on the unit torus.
#pragma once

#include <cstdint>
#include <vector>

namespace stochspec {

// Fixed point makes the phase ω·x exact modulo one turn in uint32 arithmetic, and makes
// wrapping on the torus free: integer overflow is the wrap.
struct PointSet {
  int n = 0;                      // points per realization
  int realizations = 0;           // M
  std::vector<std::uint32_t> xy;  // realization-major, interleaved: xy[2·(r·n + j) + {0,1}]

  std::uint32_t x(int r, int j) const { return xy[2 * (std::size_t(r) * n + j)]; }
  std::uint32_t y(int r, int j) const { return xy[2 * (std::size_t(r) * n + j) + 1]; }
};

inline double toUnit(std::uint32_t u) { return double(u) * 0x1p-32; }

}  // namespace stochspec
