// Welford accumulation, finalization into the paper's statistics, and the radial average.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "common/error.h"
#include "spectrum/stats.h"

namespace stochspec {
namespace {

// A K×K spectrum whose channels are filled by f(wx, wy) -> value, for exercising radialAverage directly.
template <class F>
SpectrumStats fieldOf(int k, F f) {
  SpectrumStats s;
  s.k = k;
  s.n = 1;
  s.realizations = 1;
  const std::size_t cells = std::size_t(k) * std::size_t(k);
  for (auto* channel : {&s.meanRe, &s.meanIm, &s.amplitude, &s.periodogram, &s.variance}) channel->assign(cells, 0);
  for (int wy = -k / 2; wy < k / 2; ++wy)
    for (int wx = -k / 2; wx < k / 2; ++wx) {
      const double v = f(wx, wy);
      s.periodogram[s.index(wx, wy)] = v;
      s.amplitude[s.index(wx, wy)] = 2 * v;
      s.variance[s.index(wx, wy)] = 3 * v;
    }
  return s;
}

long ringOf(int wx, int wy) { return std::lround(std::hypot(wx, wy)); }

TEST(Welford, MatchesTwoPassOnRandomData) {
  // A large offset makes the naive E[x²] − E[x]² lose most digits; Welford must not.
  std::mt19937_64 rng(7);
  std::normal_distribution<double> re(1e3, 0.5), im(-2e2, 3.0);
  std::vector<double> xs, ys;
  Welford w;
  for (int i = 0; i < 10000; ++i) {
    xs.push_back(re(rng));
    ys.push_back(im(rng));
    w.add(xs.back(), ys.back());
  }
  auto twoPass = [](const std::vector<double>& v, double& mean) {
    mean = 0;
    for (double x : v) mean += x;
    mean /= double(v.size());
    double ss = 0;
    for (double x : v) ss += (x - mean) * (x - mean);
    return ss / double(v.size() - 1);
  };
  double mx = 0, my = 0;
  const double vx = twoPass(xs, mx), vy = twoPass(ys, my);
  EXPECT_EQ(w.count, 10000);
  EXPECT_NEAR(w.meanRe, mx, 1e-12 * std::abs(mx));
  EXPECT_NEAR(w.meanIm, my, 1e-12 * std::abs(my));
  EXPECT_NEAR(w.m2Re / (w.count - 1), vx, 1e-12 * vx);
  EXPECT_NEAR(w.m2Im / (w.count - 1), vy, 1e-12 * vy);
}

TEST(Welford, IdenticalInputsGiveExactlyZeroVariance) {
  Welford w;
  for (int i = 0; i < 1000; ++i) w.add(0.1, -0.7);
  EXPECT_EQ(w.meanRe, 0.1);
  EXPECT_EQ(w.meanIm, -0.7);
  EXPECT_EQ(w.m2Re, 0.0);
  EXPECT_EQ(w.m2Im, 0.0);
}

TEST(Welford, SecondMomentNeverNegative) {
  // Values one ulp apart around 1: the regime where E[x²] − E[x]² goes negative.
  std::mt19937_64 rng(11);
  std::uniform_int_distribution<int> ulps(-2, 2);
  Welford w;
  for (int i = 0; i < 100000; ++i) {
    w.add(1.0 + ulps(rng) * 0x1p-52, -1.0 + ulps(rng) * 0x1p-52);
    ASSERT_GE(w.m2Re, 0.0);
    ASSERT_GE(w.m2Im, 0.0);
  }
}

TEST(Finalize, ConstantSpectrum) {
  const int k = 4, n = 16, m = 50;
  std::vector<Welford> states(k * k);
  for (std::size_t i = 0; i < states.size(); ++i)
    for (int r = 0; r < m; ++r) states[i].add(0.25 * double(i), -0.5);
  const SpectrumStats s = finalize(k, n, states);
  EXPECT_EQ(s.k, k);
  EXPECT_EQ(s.n, n);
  EXPECT_EQ(s.realizations, m);
  for (std::size_t i = 0; i < states.size(); ++i) {
    const double re = 0.25 * double(i);
    EXPECT_EQ(s.meanRe[i], re);
    EXPECT_EQ(s.meanIm[i], -0.5);
    EXPECT_DOUBLE_EQ(s.amplitude[i], std::hypot(re, 0.5));
    EXPECT_EQ(s.variance[i], 0.0);
    EXPECT_DOUBLE_EQ(s.periodogram[i], n * (re * re + 0.25));
  }
}

TEST(Finalize, PeriodogramIsNTimesMeanSquaredModulus) {
  const int k = 2, n = 64;
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(-1, 1);
  std::vector<Welford> states(k * k);
  std::vector<double> sumSq(states.size(), 0), sumRe(states.size(), 0), sumRe2(states.size(), 0),
      sumIm(states.size(), 0), sumIm2(states.size(), 0);
  const int m = 500;
  for (int r = 0; r < m; ++r)
    for (std::size_t i = 0; i < states.size(); ++i) {
      const double re = u(rng), im = u(rng);
      states[i].add(re, im);
      sumSq[i] += re * re + im * im;
      sumRe[i] += re;
      sumRe2[i] += re * re;
      sumIm[i] += im;
      sumIm2[i] += im * im;
    }
  const SpectrumStats s = finalize(k, n, states);
  for (std::size_t i = 0; i < states.size(); ++i) {
    EXPECT_NEAR(s.periodogram[i], n * sumSq[i] / m, 1e-12 * s.periodogram[i]);
    // Unbiased: divide by M − 1 (values of order 1, so the textbook formula is accurate enough here).
    const double v = (sumRe2[i] - sumRe[i] * sumRe[i] / m + sumIm2[i] - sumIm[i] * sumIm[i] / m) / (m - 1);
    EXPECT_NEAR(s.variance[i], n * v, 1e-10 * s.variance[i]);
  }
}

TEST(Finalize, OneRealizationHasUndefinedVariance) {
  std::vector<Welford> states(4);
  for (Welford& w : states) w.add(0.3, 0.4);
  const SpectrumStats s = finalize(2, 10, states);
  for (std::size_t i = 0; i < states.size(); ++i) {
    EXPECT_TRUE(std::isnan(s.variance[i]));  // ÷ (M − 1) = 0: undefined, never a silent 0
    EXPECT_DOUBLE_EQ(s.amplitude[i], 0.5);
    EXPECT_DOUBLE_EQ(s.periodogram[i], 10 * 0.25);
  }
}

TEST(Finalize, RejectsWrongStateCount) {
  try {
    finalize(4, 1, std::vector<Welford>(15));
    FAIL() << "expected Error";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), Exit::internal);
  }
}

TEST(RadialAverage, CountsCoverEveryFrequencyInsideTheLastRing) {
  const int k = 32;
  const auto rows = radialAverage(fieldOf(k, [](int, int) { return 1.0; }));
  ASSERT_EQ(rows.size(), std::size_t(k / 2));
  std::int64_t expected = 0;
  for (int wy = -k / 2; wy < k / 2; ++wy)
    for (int wx = -k / 2; wx < k / 2; ++wx) expected += ringOf(wx, wy) < k / 2;
  std::int64_t total = 0;
  for (std::size_t r = 0; r < rows.size(); ++r) {
    EXPECT_EQ(rows[r].radius, int(r));
    total += rows[r].count;
  }
  EXPECT_EQ(total, expected);
  EXPECT_EQ(rows[0].count, 1);                    // DC alone
  EXPECT_EQ(rows[1].count, 8);                    // (±1, 0), (0, ±1), (±1, ±1): |ω| ∈ {1, √2} ⊂ [½, 3⁄2)
  EXPECT_TRUE(std::isnan(rows[0].anisotropyDb));  // one frequency has no spread
}

TEST(RadialAverage, RadiallySymmetricFieldHitsTheAnisotropyFloor) {
  const auto rows = radialAverage(fieldOf(64, [](int wx, int wy) { return 1.0 + double(ringOf(wx, wy)) / 7; }));
  for (std::size_t r = 1; r < rows.size(); ++r) {
    const double v = 1.0 + double(r) / 7;
    EXPECT_EQ(rows[r].periodogram, v) << "ring " << r;  // Welford's mean of equal values is exact
    EXPECT_NEAR(rows[r].amplitude, 2 * v, 1e-13 * v) << "ring " << r;
    EXPECT_NEAR(rows[r].variance, 3 * v, 1e-13 * v) << "ring " << r;
    EXPECT_EQ(rows[r].anisotropyDb, -300.0) << "ring " << r;
  }
}

TEST(RadialAverage, AnisotropyIsSampleVarianceOverMeanSquared) {
  // Ring 1: the four axis neighbours hold 1, the four diagonals hold 3 → mean 2, sample variance 8/7.
  const auto rows = radialAverage(fieldOf(8, [](int wx, int wy) { return wx != 0 && wy != 0 ? 3.0 : 1.0; }));
  EXPECT_DOUBLE_EQ(rows[1].periodogram, 2.0);
  EXPECT_NEAR(rows[1].anisotropyDb, 10 * std::log10((8.0 / 7) / 4), 1e-12);
}

TEST(RadialAverage, AllZeroRingUsesTheFloorNotInfinity) {
  const auto rows = radialAverage(fieldOf(8, [](int, int) { return 0.0; }));
  for (std::size_t r = 1; r < rows.size(); ++r) EXPECT_EQ(rows[r].anisotropyDb, -300.0);
}

}  // namespace
}  // namespace stochspec
