#include "common/rng.h"

namespace stochspec {

// pcg4d (Jarzynski & Olano 2020). uint32 arithmetic wraps exactly as in GLSL.
std::array<std::uint32_t, 4> randomWords(std::uint32_t seed, std::uint32_t realization, std::uint32_t index,
                                         std::uint32_t block) {
  std::array<std::uint32_t, 4> v{seed, realization, index, block};
  for (auto& x : v) x = x * 1664525u + 1013904223u;
  auto mix = [&v] {
    v[0] += v[1] * v[3];
    v[1] += v[2] * v[0];
    v[2] += v[0] * v[1];
    v[3] += v[1] * v[2];
  };
  mix();
  for (auto& x : v) x ^= x >> 16;
  mix();
  return v;
}

}  // namespace stochspec
