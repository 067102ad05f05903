#include "samplers/cpu_samplers.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <numbers>

#include "common/error.h"
#include "common/exact_math.h"
#include "common/rng.h"
#include "samplers/poisson.h"
#include "sequence_tables.h"
#include "shared.h"

namespace stochspec {
namespace {

using gpu::kRealizationDraw;  // sample index of once-per-realization draws

// A point at x = (i + t·2⁻³²)/strata of the unit interval, as fixed point floor(x·2³²): exact in 64 bits.
std::uint32_t inStratum(std::uint32_t i, std::uint32_t t, std::uint32_t strata) {
  return std::uint32_t(((std::uint64_t(i) << 32) + t) / strata);
}

std::uint32_t centre(std::uint32_t i, std::uint32_t k) { return std::uint32_t((std::uint64_t(2 * i + 1) << 31) / k); }

// x + d on the torus, d rounded to fixed point (modulo 2³² is the wrap).
std::uint32_t wrapAdd(std::uint32_t u, double d) { return std::uint32_t(std::int64_t(u) + std::llrint(d * 0x1p32)); }

// x + d wrapped on the torus or, with `clamp`, clamped into [0, 1 − 2⁻³²] (the jitter's border option).
std::uint32_t offsetAdd(std::uint32_t u, double d, bool clamp) {
  const std::int64_t v = std::int64_t(u) + std::llrint(d * 0x1p32);
  return clamp ? std::uint32_t(std::clamp<std::int64_t>(v, 0, 0xffffffff)) : std::uint32_t(v);
}

// Twice a word centred on 0: 2w − 2³², in [−2³², 2³²).
std::int64_t centredTwice(std::uint32_t w) { return 2 * std::int64_t(w) - (std::int64_t(1) << 32); }

// The box offset (2t − 1)·s per axis, t = w·2⁻³²: exact in fp64 up to the one rounding of the product.
std::array<double, 2> boxOffset(std::uint32_t wx, std::uint32_t wy, double s) {
  return {double(centredTwice(wx)) * (s * 0x1p-32), double(centredTwice(wy)) * (s * 0x1p-32)};
}

// Uniform in the open disc of radius s: the first pair of words (x, y) of randomWords(seed, realization, j, b),
// b = 0, 1, …, two pairs per block, whose box offset lies inside it (an exact integer test, accepted with
// probability π/4). After kDiscBlocks blocks (a chance of 0.215^(2·kDiscBlocks) < 1e-42) the offset is 0.
std::array<double, 2> discOffset(std::uint32_t seed, std::uint32_t realization, std::uint32_t j, double s) {
  for (std::uint32_t b = 0; b < gpu::kDiscBlocks; ++b) {
    const auto w = randomWords(seed, realization, j, b);
    for (int pair = 0; pair < 2; ++pair) {
      const std::int64_t x = std::int64_t(w[2 * pair]) - (std::int64_t(1) << 31);
      const std::int64_t y = std::int64_t(w[2 * pair + 1]) - (std::int64_t(1) << 31);
      if (std::uint64_t(x * x) + std::uint64_t(y * y) < (std::uint64_t(1) << 62))
        return boxOffset(w[2 * pair], w[2 * pair + 1], s);
    }
  }
  return {0, 0};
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

// The Sobol direction numbers (Joe & Kuo 2008, new-joe-kuo-6.21201: degree s, coefficients a, initial m_1…m_s;
// dimension 0 is van der Corput), the Halton bases and the base-3 digit permutations, generated from
// shaders/samplers/sequence_tables.txt as the shaders' are.
using tables::kBase3Permutations;
using tables::kPrimes;
using tables::kSobolA;
using tables::kSobolM;
using tables::kSobolS;
static_assert(tables::kSequenceDims == kSequenceDims);

// Unscrambled point j of Sobol dimension d: XOR of v_k = m_k·2^(32−k) over the set bits of j, with
// m_k = ⊕_{i<s} 2^i a_i m_{k−i} ⊕ 2^s m_{k−s} ⊕ m_{k−s}.
std::uint32_t sobol(std::uint32_t j, std::uint32_t d) {
  if (d == 0) return reverseBits(j);
  const std::uint32_t s = kSobolS[d], a = kSobolA[d];
  std::uint32_t m[32], r = 0;
  for (std::uint32_t k = 0; k < 32 && (j >> k) != 0; ++k) {
    if (k < s) {
      m[k] = kSobolM[d][k];
    } else {
      std::uint32_t mk = m[k - s] ^ (m[k - s] << s);
      for (std::uint32_t i = 1; i < s; ++i)
        if ((a >> (s - 1 - i)) & 1) mk ^= m[k - i] << i;
      m[k] = mk;
    }
    if ((j >> k) & 1) r ^= m[k] << (31 - k);
  }
  return r;
}

// Matoušek's random linear scrambling: output digit p (bit 31 − p) is digit p of x plus a random combination of
// the more significant digits (a random lower-triangular matrix with unit diagonal over GF(2), which keeps every
// (t, m, s)-net a net), then a random digital shift. Rows and shift come from randomWords(seed, block, …).
std::uint32_t linearScramble(std::uint32_t x, std::uint32_t seed) {
  std::uint32_t y = 0;
  for (std::uint32_t block = 0; block < 8; ++block) {
    const auto rows = randomWords(seed, block, kRealizationDraw, 0);
    for (std::uint32_t i = 0; i < 4; ++i) {
      const std::uint32_t p = 4 * block + i, bit = 1u << (31 - p);
      const std::uint32_t row = (rows[i] & ~(2 * bit - 1)) | bit;  // digits above p, and p itself
      y |= std::uint32_t(std::popcount(x & row) & 1) << (31 - p);
    }
  }
  return y ^ randomWords(seed, 8, kRealizationDraw, 0)[0];
}

// Radical inverse of i in base 3 with kBase3Digits digits (3²⁰ < 2³²), digit d permuted by one of the six
// permutations of {0, 1, 2} picked by a hash of (seed, d, the digits before it): Owen scrambling in base 3.
std::uint32_t halton3(std::uint32_t i, std::uint32_t seed) {
  std::uint32_t rest = i, prefix = 0, numerator = 0;
  for (std::uint32_t d = 0; d < gpu::kBase3Digits; ++d) {
    const std::uint32_t digit = rest % 3;
    rest /= 3;
    numerator = numerator * 3 + kBase3Permutations[randomWords(seed, d, prefix, 3)[0] % 6][digit];
    prefix = prefix * 3 + digit;
  }
  return std::uint32_t((std::uint64_t(numerator) << 32) / gpu::kBase3Power);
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

// Owen-scrambled radical inverse in a base b ≥ 5 with as many digits as b^digits ≤ 2³² allows; digit d is
// permuted by a hash permutation of [0, b) picked by (seed, d, the digits before it).
std::uint32_t radicalInverse(std::uint32_t i, std::uint32_t b, std::uint32_t seed) {
  std::uint32_t rest = i, prefix = 0;
  std::uint64_t numerator = 0, scale = 1;
  for (std::uint32_t d = 0; scale * b <= (std::uint64_t(1) << 32); ++d) {
    const std::uint32_t digit = rest % b;
    rest /= b;
    numerator = numerator * b + permute(digit, b, randomWords(seed, d, prefix, b)[0]);
    prefix = prefix * b + digit;
    scale *= b;
  }
  return std::uint32_t((numerator << 32) / scale);
}

std::uint32_t haltonCoord(std::uint32_t j, std::uint32_t d, std::uint32_t seed) {
  if (d == 0) return owenBase2(reverseBits(j), seed);
  if (d == 1) return halton3(j, seed);
  return radicalInverse(j, kPrimes[d], seed);
}

// One realization of a family made on the host (samplers/poisson.h).
void hostPoints(const SamplerRun& run, std::uint32_t realization, std::uint32_t* out) {
  switch (run.spec.family) {
    case Family::poisson:
      poissonDisk(run, realization, out);
      return;
    case Family::poissonMaximal:
      maximalPoissonDisk(run, realization, out);
      return;
    case Family::random:
    case Family::grid:
    case Family::ujitter:
    case Family::jitter:
    case Family::gjitter:
    case Family::bjitter:
    case Family::ugjitter:
    case Family::rotgrid:
    case Family::sobol:
    case Family::sobolSkip:
    case Family::sobolShift:
    case Family::sobolLinear:
    case Family::sobolOwen:
    case Family::halton:
    case Family::hammersley:
    case Family::lhs:
      break;
  }
  throw Error(Exit::internal, "hostPoints: '" + run.spec.key + "' is made on the device");
}

}  // namespace

std::array<std::uint32_t, 2> stratifiedPoint(const SamplerSpec& spec, std::uint32_t seed, const GridScales& g,
                                             std::uint32_t realization, std::uint32_t j) {
  const std::uint32_t k = g.k, cx = j % k, cy = j / k;
  const auto once = randomWords(seed, realization, kRealizationDraw, 0);
  const auto w = randomWords(seed, realization, j, 0);
  switch (spec.family) {
    case Family::grid:
      return {centre(cx, k), centre(cy, k)};
    case Family::ujitter:
      return {inStratum(cx, once[0], k), inStratum(cy, once[1], k)};
    case Family::jitter:
      return {inStratum(cx, w[0], k), inStratum(cy, w[1], k)};
    case Family::gjitter: {
      const auto [gx, gy] = gaussianPair64(w[0], w[1]);
      return {offsetAdd(centre(cx, k), gx * g.jitter, spec.clamp), offsetAdd(centre(cy, k), gy * g.jitter, spec.clamp)};
    }
    case Family::bjitter: {
      const auto [dx, dy] = spec.radial ? discOffset(seed, realization, j, g.jitter) : boxOffset(w[0], w[1], g.jitter);
      return {offsetAdd(centre(cx, k), dx, spec.clamp), offsetAdd(centre(cy, k), dy, spec.clamp)};
    }
    case Family::ugjitter: {  // β × one shift in [0, 1/k)² per realization, then Gaussian σ per sample
      const auto [gx, gy] = gaussianPair64(w[0], w[1]);
      const double s = g.shift * 0x1p-32;
      return {wrapAdd(centre(cx, k), double(once[0]) * s + gx * g.jitter),
              wrapAdd(centre(cy, k), double(once[1]) * s + gy * g.jitter)};
    }
    case Family::rotgrid: {  // the grid centred on (½, ½), rotated by θ = 2π·once[2]·2⁻³², then shifted
      const double a = double(std::int32_t(centre(cx, k) - 0x80000000u)) * 0x1p-32;  // relative to (½, ½)
      const double b = double(std::int32_t(centre(cy, k) - 0x80000000u)) * 0x1p-32;
      const auto [c, s] = cosSinTurns64(once[2]);
      return {wrapAdd(once[0] + 0x80000000u, c * a - s * b), wrapAdd(once[1] + 0x80000000u, s * a + c * b)};
    }
    case Family::random:
    case Family::sobol:
    case Family::sobolSkip:
    case Family::sobolShift:
    case Family::sobolLinear:
    case Family::sobolOwen:
    case Family::halton:
    case Family::hammersley:
    case Family::lhs:
    case Family::poisson:
    case Family::poissonMaximal:
      break;
  }
  throw Error(Exit::internal, "stratifiedPoint: '" + spec.key + "' is not grid-based");
}

std::uint32_t sequenceCoord(const SamplerSpec& spec, std::uint32_t seed, std::uint32_t n, std::uint32_t realization,
                            std::uint32_t j, std::uint32_t d) {
  const auto seeds = randomWords(seed, realization, kRealizationDraw, 1 + d / 2);
  const std::uint32_t scramble = d % 2 == 0 ? seeds[0] : seeds[1];
  switch (spec.family) {
    case Family::sobol:  // realization r: points [r·n, (r + 1)·n) of the sequence, a stream's successive draws
      return sobol(j + realization * n, d);
    case Family::sobolSkip:  // one start index for all dimensions: the draw of dimension 0
      return sobol(j + randomWords(seed, realization, kRealizationDraw, 1)[0], d);
    case Family::sobolShift:
      return sobol(j, d) ^ scramble;
    case Family::sobolLinear:
      return linearScramble(sobol(j, d), scramble);
    case Family::sobolOwen:
      return owenBase2(sobol(j, d), scramble);
    case Family::halton:
      return haltonCoord(j, d, scramble);
    case Family::hammersley:
      return d == 0 ? owenBase2(std::uint32_t((std::uint64_t(j) << 32) / n), scramble)
                    : haltonCoord(j, d - 1, scramble);
    case Family::lhs: {  // stratum π_d(j) jittered, π_0 the identity, π_d for d ≥ 1 drawn per realization
      const std::uint32_t t = randomWords(seed, realization, j, d / 4)[d % 4];
      const std::uint32_t stratum = d == 0 ? j : permute(j, n, d % 2 == 1 ? seeds[2] : seeds[3]);
      return inStratum(stratum, t, n);
    }
    case Family::random:
    case Family::grid:
    case Family::ujitter:
    case Family::jitter:
    case Family::gjitter:
    case Family::bjitter:
    case Family::ugjitter:
    case Family::rotgrid:
    case Family::poisson:
    case Family::poissonMaximal:
      break;
  }
  throw Error(Exit::internal, "sequenceCoord: '" + spec.key + "' is not index-based");
}

std::uint32_t permuteIndex(std::uint32_t i, std::uint32_t l, std::uint32_t seed) { return permute(i, l, seed); }

GridScales gridScales(const SamplerRun& run) {
  return {std::uint32_t(std::max(1, gridSide(run.n))), samplerJitterScale(run), samplerShiftScale(run)};
}

std::uint32_t reverseBits(std::uint32_t x) {
  x = ((x >> 1) & 0x55555555u) | ((x & 0x55555555u) << 1);
  x = ((x >> 2) & 0x33333333u) | ((x & 0x33333333u) << 2);
  x = ((x >> 4) & 0x0f0f0f0fu) | ((x & 0x0f0f0f0fu) << 4);
  x = ((x >> 8) & 0x00ff00ffu) | ((x & 0x00ff00ffu) << 8);
  return (x >> 16) | (x << 16);
}

double samplerJitterScale(const SamplerRun& run) {
  const SamplerSpec& s = run.spec;
  const double unit = s.sigmaUnit == SigmaUnit::unit   ? 1.0
                      : s.sigmaUnit == SigmaUnit::perN ? double(std::max(1, run.n))
                                                       : double(std::max(1, gridSide(run.n)));
  // A 2D RMS length σ is σ/√2 per axis: E|ψ|² = 2·(σ/√2)². The disc of bjitter.radial has radius σ.
  return (s.radial && s.family == Family::gjitter ? s.sigma * std::numbers::sqrt2 / 2 : s.sigma) / unit;
}
double samplerShiftScale(const SamplerRun& run) { return run.spec.beta / std::max(1, gridSide(run.n)); }

PointSet generatePoints(const SamplerRun& run, std::uint32_t first, int count) {
  PointSet set;
  set.n = run.n;
  set.realizations = count;
  set.xy.resize(2 * std::size_t(count) * run.n);
  for (int r = 0; r < count; ++r) {
    const std::uint32_t realization = first + std::uint32_t(r);
    std::uint32_t* out = set.xy.data() + 2 * std::size_t(r) * run.n;
    switch (familyKind(run.spec.family)) {
      case FamilyKind::random:
        for (std::uint32_t j = 0; j < std::uint32_t(run.n); ++j) {
          const auto w = randomWords(run.seed, realization, j, 0);
          out[2 * j] = w[0], out[2 * j + 1] = w[1];
        }
        break;
      case FamilyKind::grid: {
        const GridScales g = gridScales(run);
        for (std::uint32_t j = 0; j < std::uint32_t(run.n); ++j) {
          const auto u = stratifiedPoint(run.spec, run.seed, g, realization, j);
          out[2 * j] = u[0], out[2 * j + 1] = u[1];
        }
        break;
      }
      case FamilyKind::sequence:
        for (std::uint32_t j = 0; j < std::uint32_t(run.n); ++j)
          for (std::uint32_t d = 0; d < 2; ++d)
            out[2 * j + d] = sequenceCoord(run.spec, run.seed, std::uint32_t(run.n), realization, j, d);
        break;
      case FamilyKind::host:
        hostPoints(run, realization, out);
        break;
    }
  }
  return set;
}

}  // namespace stochspec
