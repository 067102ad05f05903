// The fp64 reference spectrum against the definition S(ω) = (1/N) Σ_j exp(−2πi ω·x_j) evaluated naively in
// double coordinates, and against the hard cases with closed forms.
#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <numbers>
#include <random>
#include <vector>

#include "spectrum/reference.h"

namespace stochspec {
namespace {

using cd = std::complex<double>;

// exp(−2πi ω x) for x = u·2⁻³² computed in doubles: ω·x is exact (≤ 53 bits), fmod is exact, and the turn is
// brought into [−½, ½) so the angle passed to std::polar is as small as the reference's.
cd naivePhasor(int w, std::uint32_t u) {
  double turns = std::fmod(double(w) * toUnit(u), 1.0);
  if (turns >= 0.5) turns -= 1;
  if (turns < -0.5) turns += 1;
  return std::polar(1.0, -2 * std::numbers::pi * turns);
}

cd naiveSpectrum(const PointSet& p, int r, int wx, int wy) {
  cd sum = 0;
  for (int j = 0; j < p.n; ++j) sum += naivePhasor(wx, p.x(r, j)) * naivePhasor(wy, p.y(r, j));
  return sum / double(p.n);
}

PointSet randomPoints(int n, int m, unsigned seed) {
  std::mt19937 rng(seed);
  PointSet p;
  p.n = n;
  p.realizations = m;
  for (int i = 0; i < 2 * n * m; ++i) p.xy.push_back(std::uint32_t(rng()));
  return p;
}

PointSet onePoint(std::uint32_t x, std::uint32_t y) { return PointSet{1, 1, {x, y}}; }

// Index of ω in a K×K grid (pixel (x, y) ↔ ω = (x − K/2, y − K/2)).
std::size_t at(int k, int wx, int wy) { return std::size_t(wy + k / 2) * std::size_t(k) + std::size_t(wx + k / 2); }

TEST(Reference, PhasorMatchesPolarOfTheExactAngle) {
  std::mt19937 rng(1);
  std::uniform_int_distribution<int> freq(-4096, 4095);
  std::vector<std::pair<int, std::uint32_t>> cases = {{0, 0},           {0, 0x80000000u},   {1, 0x80000000u},
                                                      {-256, 1},        {255, 0xffffffffu}, {-4096, 0x12345678u},
                                                      {1, 0x40000000u}, {3, 0xc0000000u}};
  for (int i = 0; i < 20000; ++i) cases.push_back({freq(rng), std::uint32_t(rng())});
  double worst = 0;
  for (const auto& [w, u] : cases) worst = std::max(worst, std::abs(referencePhasor(w, u) - naivePhasor(w, u)));
  EXPECT_LE(worst, 1e-15);
  EXPECT_EQ(referencePhasor(0, 0x9abcdef0u), cd(1, 0));  // ω = 0 is exactly 1
}

TEST(Reference, SeparableSpectrumMatchesDirectAndNaiveSums) {
  const int k = 32, n = 100;
  const PointSet p = randomPoints(n, 2, 2);
  for (int r = 0; r < 2; ++r) {
    const auto s = referenceSpectrum(p, r, k);
    ASSERT_EQ(s.size(), std::size_t(k * k));
    double worstDirect = 0, worstNaive = 0;
    for (int wy = -k / 2; wy < k / 2; ++wy)
      for (int wx = -k / 2; wx < k / 2; ++wx) {
        const cd v = s[at(k, wx, wy)];
        worstDirect = std::max(worstDirect, std::abs(v - directSpectrum(p, r, wx, wy)));
        worstNaive = std::max(worstNaive, std::abs(v - naiveSpectrum(p, r, wx, wy)));
      }
    EXPECT_LE(worstDirect, 1e-12) << "realization " << r;
    EXPECT_LE(worstNaive, 1e-12) << "realization " << r;
  }
}

TEST(Reference, StatsAreMeanPeriodogramAndUnbiasedVarianceOverRealizations) {
  // Two-pass statistics of the naive spectra: the normalization of docs/conventions.md, computed independently.
  const int k = 8, n = 20, m = 5;
  const PointSet p = randomPoints(n, m, 3);
  const SpectrumStats s = referenceStats(p, k);
  ASSERT_EQ(s.k, k);
  ASSERT_EQ(s.n, n);
  ASSERT_EQ(s.realizations, m);
  for (int wy = -k / 2; wy < k / 2; ++wy)
    for (int wx = -k / 2; wx < k / 2; ++wx) {
      std::vector<cd> v;
      cd mean = 0;
      double power = 0;
      for (int r = 0; r < m; ++r)
        v.push_back(naiveSpectrum(p, r, wx, wy)), mean += v.back(), power += std::norm(v.back());
      mean /= double(m);
      double ss = 0;
      for (const cd& x : v) ss += std::norm(x - mean);
      const std::size_t i = s.index(wx, wy);
      EXPECT_NEAR(s.meanRe[i], mean.real(), 1e-13);
      EXPECT_NEAR(s.meanIm[i], mean.imag(), 1e-13);
      EXPECT_NEAR(s.amplitude[i], std::abs(mean), 1e-13);
      EXPECT_NEAR(s.periodogram[i], n * power / m, 1e-12 * std::max(1.0, n * power / m));
      EXPECT_NEAR(s.variance[i], n * ss / (m - 1), 1e-12 * std::max(1.0, n * ss / (m - 1)));
    }
}

TEST(Reference, DcIsOneWithZeroVariance) {
  const PointSet p = randomPoints(100, 3, 4);
  const SpectrumStats s = referenceStats(p, 8);
  const std::size_t dc = s.index(0, 0);
  EXPECT_NEAR(s.meanRe[dc], 1.0, 1e-15);
  EXPECT_EQ(s.meanIm[dc], 0.0);
  EXPECT_GE(s.variance[dc], 0.0);
  EXPECT_LE(s.variance[dc], 1e-12);
  EXPECT_NEAR(s.periodogram[dc], 100.0, 1e-12);
}

TEST(Reference, OnePointAtTheOriginIsOneEverywhere) {
  const int k = 512;
  const auto s = referenceSpectrum(onePoint(0, 0), 0, k);
  double worst = 0;
  for (const cd& v : s) worst = std::max(worst, std::abs(v - 1.0));
  EXPECT_LE(worst, 1e-15);
}

TEST(Reference, OnePointAtTheCentreAlternatesSign) {
  const int k = 512;
  const auto s = referenceSpectrum(onePoint(0x80000000u, 0x80000000u), 0, k);
  double worst = 0;
  for (int wy = -k / 2; wy < k / 2; ++wy)
    for (int wx = -k / 2; wx < k / 2; ++wx)
      worst = std::max(worst, std::abs(s[at(k, wx, wy)] - ((wx + wy) % 2 == 0 ? 1.0 : -1.0)));
  EXPECT_LE(worst, 1e-15);
}

TEST(Reference, HermitianSymmetry) {
  const int k = 32;
  const PointSet p = randomPoints(64, 1, 5);
  const auto s = referenceSpectrum(p, 0, k);
  double worst = 0;
  for (int wy = -k / 2 + 1; wy < k / 2; ++wy)  // −K/2 has no mirror inside the grid
    for (int wx = -k / 2 + 1; wx < k / 2; ++wx)
      worst = std::max(worst, std::abs(s[at(k, -wx, -wy)] - std::conj(s[at(k, wx, wy)])));
  EXPECT_LE(worst, 1e-14);
}

TEST(Reference, DuplicatingEveryPointLeavesTheSpectrumUnchanged) {
  const int k = 32, n = 50;
  const PointSet p = randomPoints(n, 1, 6);
  PointSet twice = p;
  twice.n = 2 * n;
  // The copies are appended in reverse order, so the sum is not merely repeated term by term.
  for (int j = n - 1; j >= 0; --j) twice.xy.push_back(p.x(0, j)), twice.xy.push_back(p.y(0, j));
  const auto a = referenceSpectrum(p, 0, k), b = referenceSpectrum(twice, 0, k);
  double worst = 0;
  for (std::size_t i = 0; i < a.size(); ++i) worst = std::max(worst, std::abs(a[i] - b[i]));
  EXPECT_LE(worst, 1e-12);
}

TEST(Reference, CentredGridIsOneAtTheAliasesAndZeroElsewhere) {
  // x_i = (i + ½)/16 is exactly (2i + 1)·2²⁷ in fixed point. S factorizes; at ω = 16·(a, b) every term is
  // exp(−πi(a + b)), so S = (−1)^(a+b); elsewhere each factor is a full geometric sum: 0.
  const int g = 16, k = 64;
  PointSet p;
  p.n = g * g;
  p.realizations = 2;
  for (int r = 0; r < 2; ++r)
    for (int j = 0; j < g * g; ++j)
      p.xy.push_back(std::uint32_t(2 * (j % g) + 1) << 27), p.xy.push_back(std::uint32_t(2 * (j / g) + 1) << 27);
  const SpectrumStats s = referenceStats(p, k);
  double worstAlias = 0, worstElsewhere = 0;
  for (int wy = -k / 2; wy < k / 2; ++wy)
    for (int wx = -k / 2; wx < k / 2; ++wx) {
      const std::size_t i = s.index(wx, wy);
      if (wx % g == 0 && wy % g == 0) {
        const double sign = (wx / g + wy / g) % 2 == 0 ? 1.0 : -1.0;
        worstAlias = std::max(worstAlias, std::abs(cd(s.meanRe[i], s.meanIm[i]) - sign));
      } else {
        worstElsewhere = std::max(worstElsewhere, s.amplitude[i]);
      }
      EXPECT_EQ(s.variance[i], 0.0);  // identical realizations: V ≡ 0, never a rounding residue
    }
  EXPECT_LE(worstAlias, 1e-12);
  EXPECT_LE(worstElsewhere, 1e-12);
}

TEST(Reference, ManyCopiesOfOnePointHaveUnitModulusAndThatPointsPhase) {
  // hard case 11 (direct sum: 65 536 terms per ω).
  const std::uint32_t ux = 0x3a4b5c6du, uy = 0xd1e2f304u;
  PointSet p;
  p.n = 65536;
  p.realizations = 1;
  for (int j = 0; j < p.n; ++j) p.xy.push_back(ux), p.xy.push_back(uy);
  for (const auto& [wx, wy] : std::vector<std::pair<int, int>>{{0, 0}, {1, 0}, {0, -1}, {255, -256}, {-77, 131}}) {
    const cd s = directSpectrum(p, 0, wx, wy);
    EXPECT_NEAR(std::abs(s), 1.0, 1e-10) << wx << "," << wy;
    EXPECT_LE(std::abs(s - naivePhasor(wx, ux) * naivePhasor(wy, uy)), 1e-10) << wx << "," << wy;
  }
}

}  // namespace
}  // namespace stochspec
