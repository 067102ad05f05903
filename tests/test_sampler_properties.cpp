// Defining properties of the index-based and extended grid samplers, on their CPU twins (the gpu tests
// show that the device produces the same points).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <set>

#include "common/error.h"
#include "samplers/cpu_samplers.h"
#include "samplers/sampler_key.h"

namespace stochspec {
namespace {

SamplerRun makeRun(const std::string& key, int n, std::uint32_t seed = 7) { return {parseSamplerKey(key), n, seed}; }

double signedOffset(std::uint32_t a, std::uint32_t b) { return double(std::int32_t(a - b)) * 0x1p-32; }

// A (0, m, 2)-net in base 2: every elementary box of area 2⁻ᵐ (2ᵃ × 2ᵐ⁻ᵃ cells) holds exactly one point.
void expectNet(const PointSet& set, int r, int m) {
  for (int a = 0; a <= m; ++a) {
    std::set<std::pair<std::uint32_t, std::uint32_t>> cells;
    for (int j = 0; j < set.n; ++j) {
      const std::uint32_t cx = a == 0 ? 0 : set.x(r, j) >> (32 - a);
      const std::uint32_t cy = a == m ? 0 : set.y(r, j) >> (32 - (m - a));
      cells.insert({cx, cy});
    }
    EXPECT_EQ(int(cells.size()), set.n) << "boxes 2^" << a << " x 2^" << m - a << ", realization " << r;
  }
}

TEST(SamplerProperties, SobolOwenAndHammersleyAreZeroM2Nets) {
  for (const char* key : {"sobol.owen", "hammersley"})
    for (int m : {4, 8, 10}) {
      const PointSet set = generatePoints(makeRun(key, 1 << m), 0, 3);
      for (int r = 0; r < 3; ++r) expectNet(set, r, m);
    }
}

TEST(SamplerProperties, EverySobolRandomizationButTheSkipKeepsTheNet) {
  // Unscrambled realizations are successive blocks of 2^m points, nets because Sobol is a (0, 2)-sequence; a
  // digital shift, a linear scramble (unit lower-triangular) and Owen's permute whole elementary boxes.
  for (const char* key : {"sobol", "sobol.shift", "sobol.lms", "sobol.owen"})
    for (int m : {4, 8, 10}) {
      SCOPED_TRACE(key);
      const PointSet set = generatePoints(makeRun(key, 1 << m), 0, 3);
      for (int r = 0; r < 3; ++r) expectNet(set, r, m);
    }
  // A random start index is a block of the sequence that is not aligned: not a net in general.
  const PointSet skip = generatePoints(makeRun("sobol.skip", 256), 0, 4);
  int nets = 0;
  for (int r = 0; r < 4; ++r) {
    std::set<std::pair<std::uint32_t, std::uint32_t>> cells;
    for (int j = 0; j < 256; ++j) cells.insert({skip.x(r, j) >> 28, skip.y(r, j) >> 28});
    nets += cells.size() == 256;
  }
  EXPECT_LT(nets, 4);
}

TEST(SamplerProperties, SobolVariantsDifferPerRealizationAndFromEachOther) {
  const PointSet plain = generatePoints(makeRun("sobol", 64), 0, 2);
  EXPECT_EQ(plain.x(0, 1), 0x80000000u);                                           // point 1 of van der Corput: ½
  EXPECT_EQ(plain.x(1, 0), generatePoints(makeRun("sobol", 128), 0, 1).x(0, 64));  // the next block
  for (const char* key : {"sobol.skip", "sobol.shift", "sobol.lms"}) {
    const PointSet set = generatePoints(makeRun(key, 64), 0, 2);
    EXPECT_NE(set.x(0, 0), set.x(1, 0)) << key;
    EXPECT_NE(set.xy, plain.xy) << key;
  }
  // A shift alone moves every point by the same XOR: differences between points are those of the sequence.
  const PointSet shift = generatePoints(makeRun("sobol.shift", 64), 0, 1);
  for (int j = 1; j < 64; ++j) EXPECT_EQ(shift.x(0, j) ^ shift.x(0, 0), plain.x(0, j) ^ plain.x(0, 0));
}

TEST(SamplerProperties, JitterReadingsScaleSigmaAndClampKeepsPointsInTheSquare) {
  EXPECT_DOUBLE_EQ(samplerJitterScale(makeRun("gjitter:0.5", 256)), 0.5 / 16);
  EXPECT_DOUBLE_EQ(samplerJitterScale(makeRun("gjitter.n:0.5", 256)), 0.5 / 256);
  EXPECT_DOUBLE_EQ(samplerJitterScale(makeRun("bjitter.unit:0.5", 256)), 0.5);
  EXPECT_DOUBLE_EQ(samplerJitterScale(makeRun("gjitter.radial:1", 256)), 1 / (16 * std::sqrt(2.0)));
  // Box jitter below half a cell never leaves the square: clamping changes nothing.
  EXPECT_EQ(generatePoints(makeRun("bjitter.clamp:0.45", 64), 0, 3).xy,
            generatePoints(makeRun("bjitter:0.45", 64), 0, 3).xy);
  // A wide Gaussian: every clamped coordinate equals the wrapped one or sits on the border, and some do.
  const PointSet clamped = generatePoints(makeRun("gjitter.clamp:2", 64), 0, 4);
  const PointSet wrapped = generatePoints(makeRun("gjitter:2", 64), 0, 4);
  int border = 0;
  for (std::size_t i = 0; i < clamped.xy.size(); ++i) {
    const bool onBorder = clamped.xy[i] == 0 || clamped.xy[i] == 0xffffffffu;
    border += onBorder;
    EXPECT_TRUE(onBorder || clamped.xy[i] == wrapped.xy[i]) << i;
  }
  EXPECT_GT(border, 0);
}

TEST(SamplerProperties, BoxJitterRadialIsUniformInTheDiscOfRadiusSigma) {
  // bjitter.radial:σ moves each cell centre by an offset uniform in the open disc of radius σ/k: inside it, filling
  // it (points beyond the inscribed square of half-width σ/(k√2) on every side), and with the uniform disc's
  // moments E|ψ|² = s²/2 and P(|ψ| < s/2) = ¼ (within 5 SE of 4096 offsets).
  const int n = 64, k = 8, m = 64;
  const double s = 0.9 / k;
  EXPECT_DOUBLE_EQ(samplerJitterScale(makeRun("bjitter.radial:0.9", n)), s);
  const PointSet set = generatePoints(makeRun("bjitter.radial:0.9", n), 0, m);
  const PointSet grid = generatePoints(makeRun("grid", n), 0, 1);
  double sumSquares = 0, beyond[4] = {0, 0, 0, 0};
  int inner = 0;
  for (int r = 0; r < m; ++r)
    for (int j = 0; j < n; ++j) {
      const double dx = signedOffset(set.x(r, j), grid.x(0, j)), dy = signedOffset(set.y(r, j), grid.y(0, j));
      const double l2 = dx * dx + dy * dy;
      EXPECT_LT(l2, (s + 0x1p-31) * (s + 0x1p-31)) << r << " " << j;  // the fixed point rounds by 2⁻³²
      sumSquares += l2;
      inner += l2 < s * s / 4;
      const double half = s / std::sqrt(2.0);
      beyond[0] += dx > half, beyond[1] += dx<-half, beyond[2] += dy> half, beyond[3] += dy < -half;
    }
  const double count = n * m;
  EXPECT_NEAR(sumSquares / count, s * s / 2, 5 * s * s * std::sqrt(1.0 / 12 / count));  // |ψ|²/s² has sd 1/√12
  EXPECT_NEAR(inner / count, 0.25, 5 * std::sqrt(0.25 * 0.75 / count));
  for (double b : beyond) EXPECT_GT(b, 0);
  // Its first candidate is the box offset: where that lies in the disc, the two keys give the same point.
  const PointSet box = generatePoints(makeRun("bjitter:0.9", n), 0, m);
  int same = 0;
  for (std::size_t i = 0; i < box.xy.size(); i += 2) same += box.xy[i] == set.xy[i] && box.xy[i + 1] == set.xy[i + 1];
  EXPECT_NEAR(same / count, std::numbers::pi / 4, 5 * std::sqrt(0.17 / count));
}

TEST(SamplerProperties, JitterModifiersParseToOneCanonicalKey) {
  EXPECT_EQ(parseSamplerKey("gjitter.clamp.unit:0.10").key, "gjitter.unit.clamp:0.1");
  EXPECT_EQ(parseSamplerKey("gjitter.radial.n:1").key, "gjitter.n.radial:1");
  EXPECT_EQ(parseSamplerKey("bjitter.clamp:0.1").key, "bjitter.clamp:0.1");
  const SamplerSpec s = parseSamplerKey("gjitter.unit.radial.clamp:0.2");
  EXPECT_TRUE(s.radial && s.clamp && s.sigmaUnit == SigmaUnit::unit && s.sigma == 0.2);
  EXPECT_EQ(parseSamplerKey("bjitter.radial.unit:0.5").key, "bjitter.unit.radial:0.5");
  EXPECT_EQ(parseSamplerKey("poisson.maximal").family, Family::poissonMaximal);
  EXPECT_FALSE(parseSamplerKey("poisson.maximal").onGpu());
  for (const char* bad :
       {"bjitter.radial.clamp:0.1", "bjitter.clamp.radial:0.1", "poisson.maximal:0.5", "poisson.max",
        "gjitter.n.unit:0.1", "gjitter.clamp.clamp:1", "gjitter.x:1", "gjitter.:1", "jitter.clamp", "sobol.foo"})
    EXPECT_THROW(parseSamplerKey(bad), Error) << bad;
}

TEST(SamplerProperties, SobolPrefixesOfAPowerOfTwoAreNetsToo) {
  // The first 2^m points of a 2^(m+2)-point Sobol set are a (0, m, 2)-net: the sequence property.
  const PointSet set = generatePoints(makeRun("sobol.owen", 1024), 0, 1);
  PointSet prefix;
  prefix.n = 256, prefix.realizations = 1;
  prefix.xy.assign(set.xy.begin(), set.xy.begin() + 512);
  expectNet(prefix, 0, 8);
}

TEST(SamplerProperties, HaltonStratifiesDyadicTimesTriadicBoxes) {
  // With N = 2³·3³ the base-2 × base-3 boxes of size 1/8 × 1/27 hold one point each (Owen scrambling keeps it).
  const int n = 216;
  const PointSet set = generatePoints(makeRun("halton", n), 0, 2);
  for (int r = 0; r < 2; ++r) {
    std::set<std::pair<std::uint32_t, std::uint32_t>> cells;
    for (int j = 0; j < n; ++j)
      cells.insert({set.x(r, j) >> 29, std::uint32_t((std::uint64_t(set.y(r, j)) * 27) >> 32)});
    EXPECT_EQ(int(cells.size()), n);
  }
}

TEST(SamplerProperties, LatinHypercubeHasOnePointPerRowAndColumn) {
  for (int n : {1, 7, 100, 256, 1000}) {
    const PointSet set = generatePoints(makeRun("lhs", n), 0, 2);
    for (int r = 0; r < 2; ++r) {
      std::set<std::uint32_t> rows, cols;
      for (int j = 0; j < n; ++j) {
        cols.insert(std::uint32_t((std::uint64_t(set.x(r, j)) * n) >> 32));
        rows.insert(std::uint32_t((std::uint64_t(set.y(r, j)) * n) >> 32));
      }
      EXPECT_EQ(int(cols.size()), n);
      EXPECT_EQ(int(rows.size()), n);
    }
  }
}

TEST(SamplerProperties, BoxJitterStaysInsideItsBox) {
  const int k = 16, n = k * k;
  for (double sigma : {0.1, 0.5, 1.0}) {
    const SamplerRun run = makeRun("bjitter:" + std::to_string(sigma), n);
    const PointSet set = generatePoints(run, 0, 4);
    const PointSet grid = generatePoints(makeRun("grid", n), 0, 1);
    double widest = 0;
    for (int r = 0; r < 4; ++r)
      for (int j = 0; j < n; ++j)
        widest = std::max({widest, std::abs(signedOffset(set.x(r, j), grid.x(0, j))),
                           std::abs(signedOffset(set.y(r, j), grid.y(0, j)))});
    EXPECT_LE(widest, sigma / k + 0x1p-32);
    EXPECT_GT(widest, 0.9 * sigma / k);  // and it uses the box (1024 draws: the max nears the edge)
  }
}

TEST(SamplerProperties, UgjitterLimitsAreTheGridAndALattice) {
  const int n = 100;
  EXPECT_EQ(generatePoints(makeRun("ugjitter:0,0", n), 0, 1).xy, generatePoints(makeRun("grid", n), 0, 1).xy);
  // β = 1, σ = 0: the whole grid moves by one common offset in [0, 1/k)² per realization.
  const PointSet set = generatePoints(makeRun("ugjitter:1,0", n), 0, 3);
  const PointSet grid = generatePoints(makeRun("grid", n), 0, 1);
  for (int r = 0; r < 3; ++r) {
    const double dx = signedOffset(set.x(r, 0), grid.x(0, 0)), dy = signedOffset(set.y(r, 0), grid.y(0, 0));
    EXPECT_GE(dx, 0);
    EXPECT_LT(dx, 0.1);
    for (int j = 1; j < n; ++j) {
      EXPECT_NEAR(signedOffset(set.x(r, j), grid.x(0, j)), dx, 0x1p-31);
      EXPECT_NEAR(signedOffset(set.y(r, j), grid.y(0, j)), dy, 0x1p-31);
    }
  }
}

TEST(SamplerProperties, RotatedGridIsPerfectlyRegularInEveryRealization) {
  const int k = 16, n = k * k;
  const PointSet set = generatePoints(makeRun("rotgrid", n), 0, 4);
  std::set<std::uint32_t> firstPoints;
  for (int r = 0; r < 4; ++r) {
    // Neighbours along a row differ by the same rotated step (c, s)/k, of length 1/k, everywhere.
    const double sx = signedOffset(set.x(r, 1), set.x(r, 0)), sy = signedOffset(set.y(r, 1), set.y(r, 0));
    EXPECT_NEAR(std::hypot(sx, sy), 1.0 / k, 1e-9);
    for (int j = 0; j < n; ++j) {
      if (j % k == k - 1) continue;
      EXPECT_NEAR(signedOffset(set.x(r, j + 1), set.x(r, j)), sx, 1e-9);
      EXPECT_NEAR(signedOffset(set.y(r, j + 1), set.y(r, j)), sy, 1e-9);
    }
    firstPoints.insert(set.x(r, 0));
  }
  EXPECT_EQ(firstPoints.size(), 4u);  // every realization is rotated and shifted anew
}

TEST(SamplerProperties, RandomizedSequencesDifferPerRealizationAndRepeatPerSeed) {
  for (const char* key : {"sobol.owen", "halton", "hammersley", "lhs", "bjitter:0.2", "ugjitter:1,0.25", "rotgrid"}) {
    const SamplerRun run = makeRun(key, 256);
    const PointSet a = generatePoints(run, 0, 2), b = generatePoints(run, 0, 2);
    EXPECT_EQ(a.xy, b.xy) << key;
    EXPECT_FALSE(std::equal(a.xy.begin(), a.xy.begin() + 512, a.xy.begin() + 512)) << key;
    EXPECT_NE(generatePoints(makeRun(key, 256, 8), 0, 1).xy, generatePoints(run, 0, 1).xy) << key;
  }
}

TEST(SamplerProperties, KeysRoundTripThroughTheirCanonicalForm) {
  EXPECT_EQ(parseSamplerKey("ugjitter:1.0,0.250").key, "ugjitter:1,0.25");
  EXPECT_EQ(parseSamplerKey("halton.owen").key, "halton");
  EXPECT_EQ(parseSamplerKey("hammersley.owen").key, "hammersley");
  EXPECT_THROW(parseSamplerKey("ugjitter:0.5"), Error);
  EXPECT_THROW(parseSamplerKey("ugjitter:1.5,0.1"), Error);
  EXPECT_THROW(parseSamplerKey("bjitter:-1"), Error);
  EXPECT_THROW(parseSamplerKey("sobol.owen:3"), Error);
  EXPECT_THROW(validatePointCount(parseSamplerKey("rotgrid"), 200), Error);
  EXPECT_NO_THROW(validatePointCount(parseSamplerKey("lhs"), 200));
}

}  // namespace
}  // namespace stochspec
