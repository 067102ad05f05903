// The spatial measures on the CPU twin: hand-computed discrepancies, the L2-star discrepancy integrated exactly
// from its definition, invariances, the expectations for random points, exact pcf bins against a direct count,
// g ≡ 1 for random points, minimum distances of known sets, and option validation.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>
#include <vector>

#include "common/error.h"
#include "measures/measures.h"
#include "samplers/cpu_samplers.h"
#include "samplers/sampler_key.h"

namespace stochspec {
namespace {

PointSet makeSet(const std::vector<std::array<std::uint32_t, 2>>& pts) {
  PointSet p;
  p.n = int(pts.size());
  p.realizations = 1;
  for (const auto& q : pts) p.xy.push_back(q[0]), p.xy.push_back(q[1]);
  return p;
}

PointSet randomSets(int n, int m, std::uint32_t seed) {
  SamplerRun run{parseSamplerKey("random"), n, seed};
  return generatePoints(run, 0, m);
}

MeasureOptions only(unsigned measures, int bins = 100) {
  MeasureOptions o;
  o.measures = measures;
  o.bins = bins;
  return o;
}

double discrepancy(const MeasuresResult& r, DiscrepancyKind k, int realization = 0) {
  return r.discrepancy[std::size_t(k)][std::size_t(realization)];
}

// L2-star discrepancy from its definition, D² = ∫∫ (#{x_i < a, y_i < b}/N − ab)² da db, integrated exactly: the
// count is constant on the cells between sorted coordinates, and ∫∫ (c − ab)² over a cell is a polynomial.
double starFromDefinition(const std::vector<std::array<double, 2>>& pts) {
  std::vector<double> xs{0, 1}, ys{0, 1};
  for (const auto& p : pts) xs.push_back(p[0]), ys.push_back(p[1]);
  std::sort(xs.begin(), xs.end());
  std::sort(ys.begin(), ys.end());
  long double d2 = 0;
  for (std::size_t i = 0; i + 1 < xs.size(); ++i)
    for (std::size_t j = 0; j + 1 < ys.size(); ++j) {
      const long double a0 = xs[i], a1 = xs[i + 1], b0 = ys[j], b1 = ys[j + 1];
      if (a1 <= a0 || b1 <= b0) continue;
      int count = 0;  // points with x_i < a and y_i < b for (a, b) inside the cell
      for (const auto& p : pts) count += p[0] <= a0 && p[1] <= b0;
      const long double c = static_cast<long double>(count) / static_cast<long double>(pts.size());
      d2 += c * c * (a1 - a0) * (b1 - b0) - 2 * c * (a1 * a1 - a0 * a0) / 2 * (b1 * b1 - b0 * b0) / 2 +
            (a1 * a1 * a1 - a0 * a0 * a0) / 3 * (b1 * b1 * b1 - b0 * b0 * b0) / 3;
    }
  return double(std::sqrt(d2));
}

TEST(Measures, DiscrepanciesOfOnePointAtTheCentreByHand) {
  // One point at (½, ½), each closed form worked out by hand: A − 2·B(½, ½) + K(½, ½; ½, ½).
  const PointSet p = makeSet({{0x80000000u, 0x80000000u}});
  const MeasuresResult r = computeMeasuresCpu(p, only(kDiscrepancyMeasure));
  EXPECT_NEAR(discrepancy(r, DiscrepancyKind::l2star), std::sqrt(23.0 / 288), 1e-15);       // 1/9 − 2·(3/8)² + ¼
  EXPECT_NEAR(discrepancy(r, DiscrepancyKind::centered), 5.0 / 12, 1e-15);                  // 169/144 − 2 + 1
  EXPECT_NEAR(discrepancy(r, DiscrepancyKind::wraparound), std::sqrt(17.0) / 6, 1e-15);     // −16/9 + 9/4
  EXPECT_NEAR(discrepancy(r, DiscrepancyKind::symmetric), std::sqrt(23.0 / 18), 1e-15);     // 16/9 − 2·(3/2)² + 4
  EXPECT_NEAR(discrepancy(r, DiscrepancyKind::generalized), std::sqrt(71.0 / 288), 1e-15);  // 16/9 − 2·(11/8)² + 9/4
}

TEST(Measures, DiscrepanciesOfTwoPointsByHand) {
  // (¼, ¼) and (¾, ¾). L2-star: 1/9 − (2/2)·((15/32)² + (7/32)²) + ¼·((3/4)² + (1/4)² + 2·(1/4)²)
  // = 1/9 − 137/512 + 3/16.
  const PointSet p = makeSet({{0x40000000u, 0x40000000u}, {0xC0000000u, 0xC0000000u}});
  const MeasuresResult r = computeMeasuresCpu(p, only(kDiscrepancyMeasure));
  EXPECT_NEAR(std::pow(discrepancy(r, DiscrepancyKind::l2star), 2), 1.0 / 9 - 137.0 / 512 + 3.0 / 16, 1e-15);
  // Wrap-around: −16/9 + ¼·(2·(3/2)² + 2·(3/2 − ¼)²) (|Δ| = ½ on both axes).
  EXPECT_NEAR(std::pow(discrepancy(r, DiscrepancyKind::wraparound), 2), -16.0 / 9 + (4.5 + 2 * 1.5625) / 4, 1e-15);
  // Symmetric: 16/9 − (2/2)·2·(11/8)² + (4/4)·(1 + 1 + 2·¼) (B(¼) = B(¾) = 1 + ½ − ⅛ per axis).
  EXPECT_NEAR(std::pow(discrepancy(r, DiscrepancyKind::symmetric), 2), 16.0 / 9 - 2 * 121.0 / 64 + 2.5, 1e-15);
}

TEST(Measures, L2StarEqualsItsDefinitionIntegratedExactly) {
  std::mt19937_64 rng(7);
  for (int n : {1, 2, 3, 5, 8}) {
    std::vector<std::array<std::uint32_t, 2>> u;
    std::vector<std::array<double, 2>> x;
    for (int i = 0; i < n; ++i) {
      const std::uint32_t a = std::uint32_t(rng()), b = std::uint32_t(rng());
      u.push_back({a, b});
      x.push_back({toUnit(a), toUnit(b)});
    }
    const MeasuresResult r = computeMeasuresCpu(makeSet(u), only(kDiscrepancyMeasure));
    EXPECT_NEAR(discrepancy(r, DiscrepancyKind::l2star), starFromDefinition(x), 1e-13) << "N = " << n;
  }
}

TEST(Measures, WrapAroundIsInvariantUnderShiftsAndCentredAndSymmetricUnderReflections) {
  std::mt19937_64 rng(11);
  std::vector<std::array<std::uint32_t, 2>> u, shifted, reflected;
  for (int i = 0; i < 40; ++i) {
    const std::uint32_t a = std::uint32_t(rng()) | 1u, b = std::uint32_t(rng()) | 1u;  // never 0: 1 − x stays in [0, 1)
    u.push_back({a, b});
    shifted.push_back({a + 0x3456789Au, b + 0x9ABCDEF0u});  // a torus shift: fixed point wraps
    reflected.push_back({0u - a, 0u - b});                  // x → 1 − x on both axes
  }
  const auto o = only(kDiscrepancyMeasure);
  const MeasuresResult r = computeMeasuresCpu(makeSet(u), o), s = computeMeasuresCpu(makeSet(shifted), o),
                       f = computeMeasuresCpu(makeSet(reflected), o);
  EXPECT_NEAR(discrepancy(s, DiscrepancyKind::wraparound), discrepancy(r, DiscrepancyKind::wraparound), 1e-14);
  EXPECT_NEAR(discrepancy(f, DiscrepancyKind::centered), discrepancy(r, DiscrepancyKind::centered), 1e-14);
  EXPECT_NEAR(discrepancy(f, DiscrepancyKind::symmetric), discrepancy(r, DiscrepancyKind::symmetric), 1e-14);
  // The anchored L2-star is not reflection invariant: the check above is not vacuous.
  EXPECT_GT(std::abs(discrepancy(f, DiscrepancyKind::l2star) - discrepancy(r, DiscrepancyKind::l2star)), 1e-4);
}

TEST(Measures, RandomPointsMeetTheExpectedSquaredDiscrepancy) {
  const int n = 32, m = 400;
  const MeasuresResult r = computeMeasuresCpu(randomSets(n, m, 5), only(kDiscrepancyMeasure));
  for (DiscrepancyKind k : kDiscrepancyKinds) {
    double mean = 0, sq = 0;
    for (double d : r.discrepancy[std::size_t(k)]) mean += d * d / m, sq += d * d * d * d / m;
    const double se = std::sqrt((sq - mean * mean) / (m - 1));
    const double expected = randomDiscrepancySquared(k, n);
    EXPECT_NEAR(mean, expected, 4 * se) << discrepancyName(k) << ": E[D²] = " << expected;
    EXPECT_LT(se, 0.1 * expected) << "the test resolves E[D²] to 10 %";
  }
  // L2-star in 2D: (1/N)(2⁻² − 3⁻²).
  EXPECT_DOUBLE_EQ(randomDiscrepancySquared(DiscrepancyKind::l2star, n), (0.25 - 1.0 / 9) / n);
}

TEST(Measures, PcfEdgesAreExactAndPairsOnAnEdgeGoAbove) {
  const std::vector<std::uint64_t> e = pcfEdges(16);
  EXPECT_EQ(e[0], 0u);
  EXPECT_EQ(e[16], 1ull << 62);      // r = ½
  EXPECT_EQ(e[8], 1ull << 60);       // r = ¼
  const std::uint32_t s = 1u << 27;  // 1/32 = Δr for 16 bins
  // dx = 3Δr, dy = 4Δr: d = 5Δr exactly, the lower edge of bin 5; one unit less on x is inside bin 4.
  const PointSet p =
      makeSet({{0, 0}, {3 * s, 4 * s}, {0x80000000u, 0x80000000u}, {0x80000000u + 3 * s - 1, 0x80000000u + 4 * s}});
  const MeasuresResult r = computeMeasuresCpu(p, only(kPcfMeasure, 16));
  std::vector<std::uint64_t> expected(16, 0);
  expected[5] = 1, expected[4] = 1;  // the other four pairs are at d ≥ ½ (about 0.707 and beyond): not counted
  EXPECT_EQ(r.sums[0].pairs, expected);
  // Across the wrap: x = −1/32 and x = +1/32 are 2Δr apart, the lower edge of bin 2.
  const MeasuresResult w = computeMeasuresCpu(makeSet({{0u - s, 7}, {s, 7}}), only(kPcfMeasure, 16));
  EXPECT_EQ(w.sums[0].pairs[2], 1u);
}

TEST(Measures, PcfCountsEqualADirectCount) {
  const PointSet p = randomSets(300, 2, 9);
  const int bins = 37;
  const MeasuresResult r = computeMeasuresCpu(p, only(kPcfMeasure, bins));
  for (int k = 0; k < 2; ++k) {
    std::vector<std::uint64_t> direct(bins, 0);
    for (int i = 0; i < p.n; ++i)
      for (int j = i + 1; j < p.n; ++j) {
        auto axis = [](double a, double b) {
          const double d = std::abs(a - b);
          return std::min(d, 1 - d);
        };
        const long double dx = axis(toUnit(p.x(k, i)), toUnit(p.x(k, j))),
                          dy = axis(toUnit(p.y(k, i)), toUnit(p.y(k, j)));
        const long double d = std::sqrt(dx * dx + dy * dy);
        if (d < 0.5L) ++direct[std::size_t(d * 2 * bins)];
      }
    EXPECT_EQ(r.sums[std::size_t(k)].pairs, direct);
  }
}

TEST(Measures, PcfOfRandomPointsIsOne) {
  const int n = 200, m = 40, bins = 25;
  const MeasuresResult r = computeMeasuresCpu(randomSets(n, m, 3), only(kPcfMeasure, bins));
  const double pairs = double(m) * n * (n - 1) / 2;
  for (int b = 0; b < bins; ++b) {
    // Pair indicators of i.i.d. points on the torus are pairwise independent: the count is binomial.
    const double p =
        std::numbers::pi * (std::pow(r.pcf.rHigh[std::size_t(b)], 2) - std::pow(r.pcf.rLow[std::size_t(b)], 2));
    const double sigma = std::sqrt(pairs * p * (1 - p)) / (pairs * p);
    EXPECT_NEAR(r.pcf.g[std::size_t(b)], 1.0, 5 * sigma) << "bin " << b;
    EXPECT_GT(r.pcf.gSd[std::size_t(b)], 0);
  }
  EXPECT_DOUBLE_EQ(r.pcf.rLow[1], 1.0 / 50);
}

TEST(Measures, MinimumDistanceOfAGridAndAcrossTheWrap) {
  // 16 × 16 cell centres: d_min = 1/16, relative radius (1/k) / sqrt(2/(√3 k²)) = (√3 / 2)^½.
  std::vector<std::array<std::uint32_t, 2>> grid;
  for (std::uint32_t i = 0; i < 16; ++i)
    for (std::uint32_t j = 0; j < 16; ++j) grid.push_back({(2 * i + 1) << 27, (2 * j + 1) << 27});
  const MeasuresResult r = computeMeasuresCpu(makeSet(grid), only(kMinDistanceMeasure));
  EXPECT_EQ(r.minDistance[0], 1.0 / 16);
  EXPECT_NEAR(r.relativeRadius[0], std::sqrt(std::sqrt(3.0) / 2), 1e-15);
  // 0.01 and 0.99 are 0.02 apart on the torus (here exactly 2⁻⁶ apart).
  const MeasuresResult w = computeMeasuresCpu(makeSet({{0u - (1u << 25), 5}, {1u << 25, 5}, {1u << 31, 1u << 31}}),
                                              only(kMinDistanceMeasure));
  EXPECT_EQ(w.minDistance[0], 1.0 / 64);
}

TEST(Measures, PoissonDiskSetsKeepTheirRadius) {
  // poisson:0.6 throws darts at least 0.6·d_max(N) apart: the relative radius is at least 0.6, and dense packing
  // keeps it well below 1.
  const SamplerRun run{parseSamplerKey("poisson:0.6"), 256, 2};
  const MeasuresResult r = computeMeasuresCpu(generatePoints(run, 0, 3), only(kMinDistanceMeasure));
  ASSERT_EQ(r.relativeRadius.size(), 3u);
  for (double rho : r.relativeRadius) {
    EXPECT_GE(rho, 0.6 - 1e-9);
    EXPECT_LT(rho, 0.7);
  }
}

TEST(Measures, OptionsAreValidated) {
  EXPECT_EQ(parseMeasures("pcf,mindist"), unsigned(kPcfMeasure | kMinDistanceMeasure));
  EXPECT_EQ(measuresName(kAllMeasures), "pcf,discrepancy,mindist");
  EXPECT_THROW(parseMeasures("pcf,spectrum"), Error);
  EXPECT_THROW(parseMeasures("pcf,pcf"), Error);
  EXPECT_THROW(parseMeasures(""), Error);
  EXPECT_THROW(parseDiscrepancyKind("star"), Error);
  EXPECT_EQ(parseDiscrepancyKind("wraparound"), DiscrepancyKind::wraparound);
  const PointSet one = makeSet({{1, 2}});
  EXPECT_THROW(computeMeasuresCpu(one, only(kPcfMeasure)), Error);
  EXPECT_NO_THROW(computeMeasuresCpu(one, only(kDiscrepancyMeasure)));
  EXPECT_THROW(computeMeasuresCpu(randomSets(4, 1, 1), only(kPcfMeasure, 0)), Error);
  EXPECT_THROW(computeMeasuresCpu(randomSets(4, 1, 1), only(kPcfMeasure, 513)), Error);
}

}  // namespace
}  // namespace stochspec
