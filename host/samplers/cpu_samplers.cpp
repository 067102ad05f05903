#include "samplers/cpu_samplers.h"

#include <bit>
#include <cmath>
#include <numbers>

#include "common/rng.h"
#include "samplers/poisson.h"

namespace stochspec {
namespace {

constexpr std::uint32_t kRealizationDraw = 0xffffffffu;  // sample index of once-per-realization draws

// A point at x = (i + t·2⁻³²)/strata of the unit interval, as fixed point floor(x·2³²): exact in 64 bits.
std::uint32_t inStratum(std::uint32_t i, std::uint32_t t, std::uint32_t strata) {
  return std::uint32_t(((std::uint64_t(i) << 32) + t) / strata);
}

std::uint32_t centre(std::uint32_t i, std::uint32_t k) { return std::uint32_t((std::uint64_t(2 * i + 1) << 31) / k); }

// x + d on the torus, d rounded to fixed point (modulo 2³² is the wrap).
std::uint32_t wrapAdd(std::uint32_t u, double d) { return std::uint32_t(std::int64_t(u) + std::llrint(d * 0x1p32)); }

// Two independent N(0, 1) numbers from two uniform words (Box–Muller).
std::pair<double, double> gaussianPair(std::uint32_t w0, std::uint32_t w1) {
  const double radius = std::sqrt(-2.0 * std::log(openUnit(w0)));
  const double angle = 2 * std::numbers::pi * double(std::int32_t(w1)) * 0x1p-32;
  return {radius * std::cos(angle), radius * std::sin(angle)};
}

void stratified(const SamplerRun& run, std::uint32_t realization, std::uint32_t* out) {
  const auto k = std::uint32_t(gridSide(run.n));
  const double jitter = samplerJitterScale(run), shift = samplerShiftScale(run);
  const auto once = randomWords(run.seed, realization, kRealizationDraw, 0);
  for (std::uint32_t j = 0; j < std::uint32_t(run.n); ++j) {
    const std::uint32_t cx = j % k, cy = j / k;
    std::uint32_t* u = out + 2 * j;
    const auto w = randomWords(run.seed, realization, j, 0);
    switch (run.spec.family) {
      case Family::grid:
        u[0] = centre(cx, k), u[1] = centre(cy, k);
        break;
      case Family::ujitter:
        u[0] = inStratum(cx, once[0], k), u[1] = inStratum(cy, once[1], k);
        break;
      case Family::jitter:
        u[0] = inStratum(cx, w[0], k), u[1] = inStratum(cy, w[1], k);
        break;
      case Family::gjitter: {
        const auto [gx, gy] = gaussianPair(w[0], w[1]);
        u[0] = wrapAdd(centre(cx, k), gx * jitter), u[1] = wrapAdd(centre(cy, k), gy * jitter);
        break;
      }
      case Family::bjitter: {  // uniform offset (2t − 1)·σ/k per axis, t = w·2⁻³²
        const double scale = jitter * 0x1p-32;
        u[0] = wrapAdd(centre(cx, k), double(2 * std::int64_t(w[0]) - (std::int64_t(1) << 32)) * scale);
        u[1] = wrapAdd(centre(cy, k), double(2 * std::int64_t(w[1]) - (std::int64_t(1) << 32)) * scale);
        break;
      }
      case Family::ugjitter: {  // β × one shift in [0, 1/k)² per realization, then Gaussian σ per sample
        const auto [gx, gy] = gaussianPair(w[0], w[1]);
        const double s = shift * 0x1p-32;
        u[0] = wrapAdd(centre(cx, k), double(once[0]) * s + gx * jitter);
        u[1] = wrapAdd(centre(cy, k), double(once[1]) * s + gy * jitter);
        break;
      }
      default: {  // rotgrid: the grid centred on (½, ½), rotated by θ = 2π·once[2]·2⁻³², then shifted
        const double theta = 2 * std::numbers::pi * double(std::int32_t(once[2])) * 0x1p-32;
        const double a = (cx + 0.5) / k - 0.5, b = (cy + 0.5) / k - 0.5;
        const double c = std::cos(theta), s = std::sin(theta);
        u[0] = wrapAdd(once[0] + 0x80000000u, c * a - s * b);
        u[1] = wrapAdd(once[1] + 0x80000000u, s * a + c * b);
      }
    }
  }
}

// Base-2 nested uniform (Owen) scramble by hashing (Burley 2020): on the bit-reversed value every step changes
// a bit only as a function of less significant bits there, i.e. of the more significant digits of the value.
std::uint32_t owenBase2(std::uint32_t x, std::uint32_t seed) {
  x = reverseBits(x);
  x ^= x * 0x3d20adeau;
  x += seed;
  x *= (seed >> 16) | 1u;
  x ^= x * 0x05526c56u;
  x ^= x * 0x53a22864u;
  return reverseBits(x);
}

// Second Sobol dimension: generator matrix of the polynomial x + 1, direction numbers v_{k+1} = v_k ^ (v_k >> 1).
std::uint32_t sobol2(std::uint32_t i) {
  std::uint32_t v = 1u << 31, r = 0;
  for (; i; i >>= 1, v ^= v >> 1)
    if (i & 1) r ^= v;
  return r;
}

// Radical inverse of i in base 3 with 20 digits (3²⁰ < 2³²), digit d permuted by one of the six permutations
// of {0, 1, 2} picked by a hash of (seed, d, the digits before it): Owen scrambling in base 3.
std::uint32_t halton3(std::uint32_t i, std::uint32_t seed) {
  static constexpr int kPermutations[6][3] = {{0, 1, 2}, {0, 2, 1}, {1, 0, 2}, {1, 2, 0}, {2, 0, 1}, {2, 1, 0}};
  std::uint32_t rest = i, prefix = 0, numerator = 0;
  for (std::uint32_t d = 0; d < 20; ++d) {
    const std::uint32_t digit = rest % 3;
    rest /= 3;
    numerator = numerator * 3 + std::uint32_t(kPermutations[randomWords(seed, d, prefix, 3)[0] % 6][digit]);
    prefix = prefix * 3 + digit;
  }
  return std::uint32_t((std::uint64_t(numerator) << 32) / 3486784401u);
}

// Kensler's hash permutation of [0, l) (Correlated Multi-Jittered Sampling, 2013), cycle-walked into range.
std::uint32_t permute(std::uint32_t i, std::uint32_t l, std::uint32_t p) {
  std::uint32_t w = l - 1;
  w |= w >> 1, w |= w >> 2, w |= w >> 4, w |= w >> 8, w |= w >> 16;
  do {
    i ^= p, i *= 0xe170893du, i ^= p >> 16, i ^= (i & w) >> 4, i ^= p >> 8, i *= 0x0929eb3fu;
    i ^= p >> 23, i ^= (i & w) >> 1, i *= 1u | p >> 27, i *= 0x6935fa69u, i ^= (i & w) >> 11;
    i *= 0x74dcb303u, i ^= (i & w) >> 2, i *= 0x9e501cc3u, i ^= (i & w) >> 2, i *= 0xc860a3dfu;
    i &= w, i ^= i >> 5;
  } while (i >= l);
  return (i + p) % l;
}

void sequence(const SamplerRun& run, std::uint32_t realization, std::uint32_t* out) {
  const auto seeds = randomWords(run.seed, realization, kRealizationDraw, 1);
  const auto n = std::uint32_t(run.n);
  for (std::uint32_t j = 0; j < n; ++j) {
    std::uint32_t* u = out + 2 * j;
    switch (run.spec.family) {
      case Family::sobolOwen:
        u[0] = owenBase2(reverseBits(j), seeds[0]), u[1] = owenBase2(sobol2(j), seeds[1]);
        break;
      case Family::halton:
        u[0] = owenBase2(reverseBits(j), seeds[0]), u[1] = halton3(j, seeds[1]);
        break;
      case Family::hammersley:
        u[0] = owenBase2(std::uint32_t((std::uint64_t(j) << 32) / n), seeds[0]);
        u[1] = owenBase2(reverseBits(j), seeds[1]);
        break;
      default: {  // lhs
        const auto t = randomWords(run.seed, realization, j, 0);
        u[0] = inStratum(j, t[0], n), u[1] = inStratum(permute(j, n, seeds[2]), t[1], n);
      }
    }
  }
}

}  // namespace

std::uint32_t reverseBits(std::uint32_t x) {
  x = ((x >> 1) & 0x55555555u) | ((x & 0x55555555u) << 1);
  x = ((x >> 2) & 0x33333333u) | ((x & 0x33333333u) << 2);
  x = ((x >> 4) & 0x0f0f0f0fu) | ((x & 0x0f0f0f0fu) << 4);
  x = ((x >> 8) & 0x00ff00ffu) | ((x & 0x00ff00ffu) << 8);
  return (x >> 16) | (x << 16);
}

double samplerJitterScale(const SamplerRun& run) { return run.spec.sigma / std::max(1, gridSide(run.n)); }
double samplerShiftScale(const SamplerRun& run) { return run.spec.beta / std::max(1, gridSide(run.n)); }

PointSet generatePoints(const SamplerRun& run, std::uint32_t first, int count) {
  PointSet set;
  set.n = run.n;
  set.realizations = count;
  set.xy.resize(2 * std::size_t(count) * run.n);
  for (int r = 0; r < count; ++r) {
    const std::uint32_t realization = first + std::uint32_t(r);
    std::uint32_t* out = set.xy.data() + 2 * std::size_t(r) * run.n;
    if (run.spec.family == Family::random) {
      for (std::uint32_t j = 0; j < std::uint32_t(run.n); ++j) {
        const auto w = randomWords(run.seed, realization, j, 0);
        out[2 * j] = w[0], out[2 * j + 1] = w[1];
      }
    } else if (run.spec.family == Family::poisson) {
      poissonDisk(run, realization, out);
    } else if (run.spec.sequence()) {
      sequence(run, realization, out);
    } else {
      stratified(run, realization, out);
    }
  }
  return set;
}

}  // namespace stochspec
