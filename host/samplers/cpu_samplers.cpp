#include "samplers/cpu_samplers.h"

#include <cmath>
#include <numbers>

#include "common/rng.h"
#include "samplers/poisson.h"

namespace stochspec {
namespace {

// A point at x = (i + t·2⁻³²)/k of the unit interval, as fixed point floor(x·2³²): exact in 64 bits.
std::uint32_t inStratum(std::uint32_t i, std::uint32_t t, std::uint32_t k) {
  return std::uint32_t(((std::uint64_t(i) << 32) + t) / k);
}

std::uint32_t centre(std::uint32_t i, std::uint32_t k) { return std::uint32_t((std::uint64_t(2 * i + 1) << 31) / k); }

// x + d on the torus, d rounded to fixed point (modulo 2³² is the wrap).
std::uint32_t wrapAdd(std::uint32_t u, double d) { return std::uint32_t(std::int64_t(u) + std::llrint(d * 0x1p32)); }

void stratified(const SamplerRun& run, std::uint32_t realization, std::uint32_t* out) {
  const auto k = std::uint32_t(gridSide(run.n));
  const auto shift = randomWords(run.seed, realization, 0xffffffffu, 0);  // one draw per realization
  for (std::uint32_t j = 0; j < std::uint32_t(run.n); ++j) {
    std::uint32_t cx = j % k, cy = j / k;
    std::uint32_t* u = out + 2 * j;
    const auto w = randomWords(run.seed, realization, j, 0);
    switch (run.spec.family) {
      case Family::grid:
        u[0] = centre(cx, k), u[1] = centre(cy, k);
        break;
      case Family::ujitter:
        u[0] = inStratum(cx, shift[0], k), u[1] = inStratum(cy, shift[1], k);
        break;
      case Family::jitter:
        u[0] = inStratum(cx, w[0], k), u[1] = inStratum(cy, w[1], k);
        break;
      default: {  // gjitter: Box–Muller pair → independent N(0, 1) offsets per axis
        double radius = std::sqrt(-2.0 * std::log(openUnit(w[0])));
        double angle = 2 * std::numbers::pi * double(std::int32_t(w[1])) * 0x1p-32;
        double scale = run.spec.sigma / k;
        u[0] = wrapAdd(centre(cx, k), radius * std::cos(angle) * scale);
        u[1] = wrapAdd(centre(cy, k), radius * std::sin(angle) * scale);
      }
    }
  }
}

}  // namespace

PointSet generatePoints(const SamplerRun& run, std::uint32_t first, int count) {
  PointSet set;
  set.n = run.n;
  set.realizations = count;
  set.xy.resize(2 * std::size_t(count) * run.n);
  for (int r = 0; r < count; ++r) {
    std::uint32_t realization = first + std::uint32_t(r);
    std::uint32_t* out = set.xy.data() + 2 * std::size_t(r) * run.n;
    if (run.spec.family == Family::random) {
      for (std::uint32_t j = 0; j < std::uint32_t(run.n); ++j) {
        const auto w = randomWords(run.seed, realization, j, 0);
        out[2 * j] = w[0], out[2 * j + 1] = w[1];
      }
    } else if (run.spec.family == Family::poisson) {
      poissonDisk(run, realization, out);
    } else {
      stratified(run, realization, out);
    }
  }
  return set;
}

}  // namespace stochspec
