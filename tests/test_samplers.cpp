// Sampler keys, point-count validation and the CPU twins of the samplers, checked against the definitions
// (strata, cell centres, Gaussian statistics, minimum distances) rather than against the generator's own
// code.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "common/error.h"
#include "samplers/cpu_samplers.h"
#include "samplers/poisson.h"
#include "samplers/sampler_key.h"

namespace stochspec {
namespace {

SamplerRun makeRun(const std::string& key, int n, std::uint32_t seed = 1) {
  SamplerRun run;
  run.spec = parseSamplerKey(key);
  run.n = n;
  run.seed = seed;
  return run;
}

template <class F>
std::string expectError(Exit code, F f) {
  try {
    f();
    ADD_FAILURE() << "expected an Error";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), code) << e.what();
    return e.what();
  }
  return "";
}

// Upper p-quantile of the chi-square distribution with `dof` degrees of freedom (Wilson–Hilferty; accurate to
// well under 1 % for dof ≥ 10). z is the standard normal upper quantile of p.
double chiSquareQuantile(double dof, double z) {
  const double a = 2.0 / (9.0 * dof);
  return dof * std::pow(1.0 - a + z * std::sqrt(a), 3.0);
}
constexpr double kZ1e4 = 3.719016;  // P(Z > z) = 1e-4

// floor(x·2³²) of the centre (i + ½)/k, in 64-bit long double: an independent route to the fixed-point
// centre.
std::uint32_t centreOf(int i, int k) {
  return std::uint32_t(std::floor((static_cast<long double>(i) + 0.5L) / k * 0x1p32L));
}

// The stratum (0 … k−1) that a fixed-point coordinate falls in.
int stratumOf(std::uint32_t u, int k) { return int((std::uint64_t(u) * std::uint64_t(k)) >> 32); }

// Signed toroidal offset of u from c, in units of the unit square.
double offset(std::uint32_t u, std::uint32_t c) { return double(std::int32_t(u - c)) * 0x1p-32; }

// ---- sampler keys ----------------------------------------------------------------------------------------

TEST(SamplerKey, ParsesEveryFamily) {
  EXPECT_EQ(parseSamplerKey("random").family, Family::random);
  EXPECT_EQ(parseSamplerKey("grid").family, Family::grid);
  EXPECT_EQ(parseSamplerKey("ujitter").family, Family::ujitter);
  EXPECT_EQ(parseSamplerKey("jitter").family, Family::jitter);
  const SamplerSpec g = parseSamplerKey("gjitter:0.25");
  EXPECT_EQ(g.family, Family::gjitter);
  EXPECT_EQ(g.sigma, 0.25);
  EXPECT_EQ(parseSamplerKey("gjitter:0").sigma, 0.0);
  EXPECT_EQ(parseSamplerKey("gjitter:1e-6").sigma, 1e-6);
  const SamplerSpec p = parseSamplerKey("poisson");
  EXPECT_EQ(p.family, Family::poisson);
  EXPECT_EQ(p.poissonRadius, 0.75);  // the documented default
  EXPECT_EQ(parseSamplerKey("poisson:0.5").poissonRadius, 0.5);
}

TEST(SamplerKey, GridBasedAndDeviceFamilies) {
  for (const char* key : {"grid", "ujitter", "jitter", "gjitter:0.1"})
    EXPECT_TRUE(parseSamplerKey(key).gridBased()) << key;
  for (const char* key : {"random", "poisson"}) EXPECT_FALSE(parseSamplerKey(key).gridBased()) << key;
  EXPECT_FALSE(parseSamplerKey("poisson").onGpu());
  EXPECT_TRUE(parseSamplerKey("gjitter:0.1").onGpu());
}

// The kinds come from the one list (shaders/common/shared.h) and the twins follow them: a family of another kind
// is refused with an internal error, never computed as some other strategy.
TEST(SamplerKey, TwinsRefuseEveryFamilyNotOfTheirKind) {
  const GridScales g{8, 0.01, 0.01};
  for (const Family f : allFamilies()) {
    SamplerSpec spec;
    spec.family = f;
    const bool grid = familyKind(f) == FamilyKind::grid, sequence = familyKind(f) == FamilyKind::sequence;
    EXPECT_EQ(spec.gridBased(), grid);
    EXPECT_EQ(spec.sequence(), sequence);
    EXPECT_EQ(spec.onGpu(), familyKind(f) != FamilyKind::host);
    if (grid)
      EXPECT_NO_THROW(stratifiedPoint(spec, 1, g, 0, 3)) << std::uint32_t(f);
    else
      EXPECT_THROW(stratifiedPoint(spec, 1, g, 0, 3), Error) << std::uint32_t(f);
    if (sequence)
      EXPECT_NO_THROW(sequenceCoord(spec, 1, 64, 0, 3, 0)) << std::uint32_t(f);
    else
      EXPECT_THROW(sequenceCoord(spec, 1, 64, 0, 3, 0), Error) << std::uint32_t(f);
  }
}

TEST(SamplerKey, CanonicalKeyIsStableUnderReparsing) {
  for (const char* key : {"random", "grid", "ujitter", "jitter", "gjitter:0.25", "gjitter:0", "poisson:0.5"}) {
    const SamplerSpec spec = parseSamplerKey(key);
    EXPECT_EQ(spec.key, key);  // an already canonical key is written to outputs as typed
    const SamplerSpec again = parseSamplerKey(spec.key);
    EXPECT_EQ(again.key, spec.key);
    EXPECT_EQ(again.family, spec.family);
    EXPECT_EQ(again.sigma, spec.sigma);
    EXPECT_EQ(again.poissonRadius, spec.poissonRadius);
  }
}

TEST(SamplerKey, EquivalentSpellingsShareOneCanonicalKey) {
  // The key names output files and detects duplicate runs, so one sampler must have one key.
  EXPECT_EQ(parseSamplerKey("gjitter:0.10").key, "gjitter:0.1");
  EXPECT_EQ(parseSamplerKey("gjitter:1e-1").key, "gjitter:0.1");
  EXPECT_EQ(parseSamplerKey("poisson:0.50").key, parseSamplerKey("poisson:0.5").key);
}

TEST(SamplerKey, Errors) {
  for (const char* key : {"",
                          "foo",
                          "Random",
                          "jitter2",
                          "gjitter",
                          "gjitter:",
                          "gjitter:-0.1",
                          "gjitter:abc",
                          "gjitter:0.1x",
                          "gjitter:nan",
                          "gjitter:inf",
                          "gjitter:0.1:2",
                          "random:1",
                          "grid:",
                          "jitter:0.5",
                          "ujitter:1",
                          "poisson:0",
                          "poisson:-1",
                          "poisson:0.8",
                          "poisson:x"}) {
    SCOPED_TRACE(key);
    expectError(Exit::usage, [&] { parseSamplerKey(key); });
  }
  // Messages say what was wrong and with which key.
  EXPECT_NE(expectError(Exit::usage, [] { parseSamplerKey("foo"); }).find("foo"), std::string::npos);
  EXPECT_NE(expectError(Exit::usage, [] { parseSamplerKey("gjitter"); }).find("σ"), std::string::npos);
  EXPECT_NE(expectError(Exit::usage, [] { parseSamplerKey("gjitter:abc"); }).find("abc"), std::string::npos);
  EXPECT_NE(expectError(Exit::usage, [] { parseSamplerKey("random:1"); }).find("random:1"), std::string::npos);
}

// ---- point counts ----------------------------------------------------------------------------------------

TEST(PointCount, Validation) {
  for (const char* key : {"random", "grid", "jitter", "poisson"}) {
    SCOPED_TRACE(key);
    const SamplerSpec spec = parseSamplerKey(key);
    expectError(Exit::usage, [&] { validatePointCount(spec, 0); });
    expectError(Exit::usage, [&] { validatePointCount(spec, -1); });
    expectError(Exit::usage, [&] { validatePointCount(spec, (1LL << 24) + 1); });
    validatePointCount(spec, 1);  // 1 = 1²
    validatePointCount(spec, 256);
  }
  for (const char* key : {"grid", "ujitter", "jitter", "gjitter:0.1"}) {
    SCOPED_TRACE(key);
    const std::string message = expectError(Exit::usage, [&] { validatePointCount(parseSamplerKey(key), 250); });
    EXPECT_NE(message.find("250"), std::string::npos) << message;
    validatePointCount(parseSamplerKey(key), 4096);
  }
  validatePointCount(parseSamplerKey("random"), 250);  // no grid, any count
  validatePointCount(parseSamplerKey("poisson"), 250);
}

TEST(PointCount, GridSide) {
  EXPECT_EQ(gridSide(1), 1);
  EXPECT_EQ(gridSide(256), 16);
  EXPECT_EQ(gridSide(4096), 64);
  EXPECT_EQ(gridSide(4095), 0);
  EXPECT_EQ(gridSide(0), 0);
  EXPECT_EQ(gridSide(-4), 0);
  EXPECT_EQ(gridSide(16777216), 4096);
  EXPECT_EQ(gridSide(16777215), 0);
}

// ---- generated points ------------------------------------------------------------------------------------

TEST(Points, RandomIsUniformByChiSquare) {
  // 16×16 cells at N = 4096: 16 expected per cell, 255 degrees of freedom, rejected at p = 1e-4 (≈ 348).
  const int n = 4096, cells = 16;
  const double threshold = chiSquareQuantile(cells * cells - 1, kZ1e4);
  const PointSet p = generatePoints(makeRun("random", n, 3), 0, 4);
  for (int r = 0; r < p.realizations; ++r) {
    std::vector<int> count(cells * cells, 0);
    for (int j = 0; j < n; ++j) count[std::size_t(stratumOf(p.y(r, j), cells) * cells + stratumOf(p.x(r, j), cells))]++;
    const double expected = double(n) / (cells * cells);
    double chi2 = 0;
    for (int c : count) chi2 += (c - expected) * (c - expected) / expected;
    EXPECT_LT(chi2, threshold) << "realization " << r;
  }
}

TEST(Points, JitterPutsOnePointInEveryStratum) {
  const int n = 4096, k = 64;
  const PointSet p = generatePoints(makeRun("jitter", n, 5), 0, 3);
  for (int r = 0; r < p.realizations; ++r) {
    std::vector<int> count(std::size_t(n), 0);
    for (int j = 0; j < n; ++j) {
      const int sx = stratumOf(p.x(r, j), k), sy = stratumOf(p.y(r, j), k);
      EXPECT_EQ(sx, j % k);  // sample j belongs to column j mod k, row j / k
      EXPECT_EQ(sy, j / k);
      count[std::size_t(sy * k + sx)]++;
    }
    for (int c : count) ASSERT_EQ(c, 1);
  }
}

TEST(Points, JitterIsUniformInsideTheStrata) {
  // Position inside the stratum, 16 bins per axis over all 4096 strata: 15 dof, p = 1e-4.
  const int n = 4096, k = 64, bins = 16;
  const double threshold = chiSquareQuantile(bins - 1, kZ1e4);
  const PointSet p = generatePoints(makeRun("jitter", n, 6), 0, 1);
  for (int axis = 0; axis < 2; ++axis) {
    std::vector<int> count(bins, 0);
    for (int j = 0; j < n; ++j) {
      const std::uint32_t u = axis == 0 ? p.x(0, j) : p.y(0, j);
      const double inside = double(u) * 0x1p-32 * k - stratumOf(u, k);  // in [0, 1)
      count[std::size_t(inside * bins)]++;
    }
    double chi2 = 0;
    const double expected = double(n) / bins;
    for (int c : count) chi2 += (c - expected) * (c - expected) / expected;
    EXPECT_LT(chi2, threshold) << "axis " << axis;
  }
}

TEST(Points, UniformJitterIsTheGridShiftedByOneOffset) {
  // k = 16 divides 2³², so every stratum's corner is exact and the common offset is exact in fixed point.
  {
    const int n = 256, k = 16;
    const PointSet p = generatePoints(makeRun("ujitter", n, 7), 0, 3);
    std::vector<std::uint32_t> first;
    for (int r = 0; r < p.realizations; ++r) {
      const std::uint32_t dx = p.x(r, 0), dy = p.y(r, 0);  // sample 0 sits in stratum (0, 0): its offset
      EXPECT_LT(dx, 0x1p32 / k);
      EXPECT_LT(dy, 0x1p32 / k);
      for (int j = 0; j < n; ++j) {
        ASSERT_EQ(p.x(r, j), std::uint32_t(j % k) * (1u << 28) + dx) << "r " << r << " j " << j;
        ASSERT_EQ(p.y(r, j), std::uint32_t(j / k) * (1u << 28) + dy) << "r " << r << " j " << j;
      }
      first.push_back(dx);
    }
    EXPECT_NE(first[0], first[1]);  // a new shift per realization
    EXPECT_NE(first[1], first[2]);
  }
  // k = 10 does not divide 2³²: the corners floor(i·2³²/10) are rounded, so allow one unit of 2⁻³².
  {
    const int n = 100, k = 10;
    const PointSet p = generatePoints(makeRun("ujitter", n, 8), 0, 2);
    for (int r = 0; r < p.realizations; ++r) {
      const double dx = double(p.x(r, 0)), dy = double(p.y(r, 0));
      for (int j = 0; j < n; ++j) {
        const double cx = std::floor(double(j % k) * 0x1p32 / k), cy = std::floor(double(j / k) * 0x1p32 / k);
        EXPECT_NEAR(double(p.x(r, j)) - cx, dx, 1.0) << j;
        EXPECT_NEAR(double(p.y(r, j)) - cy, dy, 1.0) << j;
      }
    }
  }
}

TEST(Points, GridIsExactlyTheCellCentres) {
  for (int k : {1, 3, 10, 16, 64}) {
    SCOPED_TRACE(k);
    const PointSet p = generatePoints(makeRun("grid", k * k, 9), 0, 2);
    for (int r = 0; r < 2; ++r)
      for (int j = 0; j < k * k; ++j) {
        ASSERT_EQ(p.x(r, j), centreOf(j % k, k)) << j;
        ASSERT_EQ(p.y(r, j), centreOf(j / k, k)) << j;
      }
  }
}

TEST(Points, GaussianJitterWithZeroSigmaIsTheGridBitwise) {
  for (int n : {1, 100, 256, 4096}) {
    const PointSet g = generatePoints(makeRun("grid", n, 10), 0, 2);
    const PointSet z = generatePoints(makeRun("gjitter:0", n, 10), 0, 2);
    EXPECT_EQ(z.xy, g.xy) << n;
  }
}

TEST(Points, GaussianJitterOffsetsHaveStandardDeviationSigmaTimesSpacing) {
  // N = 4096 (spacing 1/64), σ = 0.1 spacing, 4 realizations: n = 32 768 offsets (both axes).
  // Bounds are 6 standard errors: mean σ/√n; sample std σ/√(2n); P(|d| < σ) p(1−p)/n; correlation 1/√pairs.
  const int n = 4096, k = 64, m = 4;
  const double sigma = 0.1 / k;
  const PointSet p = generatePoints(makeRun("gjitter:0.1", n, 11), 0, m);
  std::vector<double> d;
  double sxy = 0;
  for (int r = 0; r < m; ++r)
    for (int j = 0; j < n; ++j) {
      const double dx = offset(p.x(r, j), centreOf(j % k, k)), dy = offset(p.y(r, j), centreOf(j / k, k));
      d.push_back(dx);
      d.push_back(dy);
      sxy += dx * dy;
    }
  const double count = double(d.size());
  double mean = 0, ss = 0, inside = 0;
  for (double v : d) mean += v;
  mean /= count;
  for (double v : d) ss += (v - mean) * (v - mean), inside += std::abs(v) < sigma;
  const double sd = std::sqrt(ss / (count - 1));
  EXPECT_LT(std::abs(mean), 6 * sigma / std::sqrt(count));
  EXPECT_NEAR(sd / sigma, 1.0, 6 / std::sqrt(2 * count));
  const double p1 = std::erf(1 / std::sqrt(2.0));  // 0.6827
  EXPECT_NEAR(inside / count, p1, 6 * std::sqrt(p1 * (1 - p1) / count));
  const double pairs = count / 2;
  EXPECT_LT(std::abs(sxy / pairs) / (sigma * sigma), 6 / std::sqrt(pairs));  // x and y offsets independent
}

TEST(Points, GaussianJitterWrapsAroundTheTorus) {
  // σ = 0.5 spacing at k = 16: about 16 % of the border strata's points fall across the edge of the square.
  // On the torus they reappear at the far side, still close to their centre; a clamp would pile them at 0.
  const int n = 256, k = 16, m = 8;
  const double sigma = 0.5 / k;
  const PointSet p = generatePoints(makeRun("gjitter:0.5", n, 12), 0, m);
  int wrappedLow = 0, wrappedHigh = 0;
  for (int r = 0; r < m; ++r)
    for (int j = 0; j < n; ++j) {
      const int cx = j % k, cy = j / k;
      const std::uint32_t u[2] = {p.x(r, j), p.y(r, j)};
      const int c[2] = {cx, cy};
      for (int a = 0; a < 2; ++a) {
        EXPECT_LT(std::abs(offset(u[a], centreOf(c[a], k))), 7 * sigma) << "r " << r << " j " << j;
        EXPECT_NE(u[a], 0u);
        EXPECT_NE(u[a], 0xffffffffu);
        if (c[a] == 0 && u[a] > 0x80000000u) ++wrappedLow;       // stratum 0 reappearing near x = 1
        if (c[a] == k - 1 && u[a] < 0x80000000u) ++wrappedHigh;  // stratum k−1 reappearing near x = 0
      }
    }
  // 2 axes × 16 border strata × 8 realizations = 256 chances at P(Z < −1) ≈ 0.159 each: expect ≈ 41.
  EXPECT_GT(wrappedLow, 10);
  EXPECT_GT(wrappedHigh, 10);
}

TEST(Points, GaussianJitterWithSigmaOfOneSpacingStaysCentredOnTheTorus) {
  // σ = 1 spacing: offsets cross into neighbouring strata and the border ones wrap; measured on the torus
  // from each point's own centre, the mean is still 0 and the spread still σ (7σ < ½, so no offset aliases).
  const int n = 256, k = 16, m = 16;
  const double sigma = 1.0 / k;
  const PointSet p = generatePoints(makeRun("gjitter:1", n, 13), 0, m);
  double sum = 0, ss = 0;
  int count = 0;
  for (int r = 0; r < m; ++r)
    for (int j = 0; j < n; ++j) {
      const double d[2] = {offset(p.x(r, j), centreOf(j % k, k)), offset(p.y(r, j), centreOf(j / k, k))};
      for (double v : d) sum += v, ss += v * v, ++count;
    }
  EXPECT_LT(std::abs(sum / count), 6 * sigma / std::sqrt(count));
  EXPECT_NEAR(std::sqrt(ss / count) / sigma, 1.0, 6 / std::sqrt(2.0 * count));
}

TEST(Points, PoissonMinDistanceIsTheHexagonalPackingFraction) {
  // Hexagonal packing: each point owns a cell of area (√3/2)·d², so n cells fill the unit square at d below.
  for (int n : {1, 64, 256, 1000}) {
    const double d = std::sqrt(1.0 / (n * std::sqrt(3.0) / 2));
    EXPECT_NEAR(poissonMinDistance(n, 1.0), d, 1e-15 * d);
    EXPECT_NEAR(poissonMinDistance(n, 0.75), 0.75 * d, 1e-15 * d);
  }
}

TEST(Points, PoissonKeepsTheMinimumToroidalDistance) {
  for (const auto& [key, n] : std::vector<std::pair<std::string, int>>{
           {"poisson", 256}, {"poisson", 200}, {"poisson:0.5", 1000}, {"poisson", 3}}) {
    SCOPED_TRACE(key + " n " + std::to_string(n));
    const SamplerRun run = makeRun(key, n, 14);
    const double dmin = poissonMinDistance(n, run.spec.poissonRadius);
    const PointSet p = generatePoints(run, 0, 2);
    ASSERT_EQ(p.n, n);
    ASSERT_EQ(p.realizations, 2);
    ASSERT_EQ(p.xy.size(), std::size_t(2 * n * 2));
    for (int r = 0; r < 2; ++r) {
      double closest = 2;
      for (int a = 0; a < n; ++a)
        for (int b = a + 1; b < n; ++b) {
          double dx = std::abs(toUnit(p.x(r, a)) - toUnit(p.x(r, b)));
          double dy = std::abs(toUnit(p.y(r, a)) - toUnit(p.y(r, b)));
          dx = std::min(dx, 1 - dx), dy = std::min(dy, 1 - dy);
          closest = std::min(closest, std::hypot(dx, dy));
        }
      EXPECT_GE(closest, dmin * (1 - 1e-12)) << "realization " << r;
    }
  }
}

TEST(Points, PoissonWithTheDefaultRadiusFillsEveryRealization) {
  // `poisson` (ρ = 0.75, the documented default and the largest accepted) must give n points for any seed:
  // 50 seeds × 4 realizations at small n, where dart throwing is closest to jamming.
  for (int n : {16, 64}) {
    int failed = 0;
    std::string first;
    for (std::uint32_t seed = 1; seed <= 50; ++seed)
      for (std::uint32_t r = 0; r < 4; ++r) try {
          generatePoints(makeRun("poisson", n, seed), r, 1);
        } catch (const Error& e) {
          if (failed++ == 0)
            first = "seed " + std::to_string(seed) + " realization " + std::to_string(r) + ": " + e.what();
        }
    EXPECT_EQ(failed, 0) << "n = " << n << ": " << failed << " of 200 realizations failed; first: " << first;
  }
}

// The smallest toroidal distance between two points of realization r, and the largest distance from a location of
// a check grid of side g (cell centres) to its nearest point: the radius of the largest empty disc, up to the
// check grid's half-diagonal.
double closestPair(const PointSet& p, int r) {
  double closest = 2;
  for (int a = 0; a < p.n; ++a)
    for (int b = a + 1; b < p.n; ++b) {
      double dx = std::abs(toUnit(p.x(r, a)) - toUnit(p.x(r, b))), dy = std::abs(toUnit(p.y(r, a)) - toUnit(p.y(r, b)));
      closest = std::min(closest, std::hypot(std::min(dx, 1 - dx), std::min(dy, 1 - dy)));
    }
  return closest;
}
double largestGap(const PointSet& p, int r, int g) {
  double gap = 0;
  for (int iy = 0; iy < g; ++iy)
    for (int ix = 0; ix < g; ++ix) {
      double nearest = 2;
      for (int j = 0; j < p.n; ++j) {
        double dx = std::abs((ix + 0.5) / g - toUnit(p.x(r, j))), dy = std::abs((iy + 0.5) / g - toUnit(p.y(r, j)));
        nearest = std::min(nearest, std::hypot(std::min(dx, 1 - dx), std::min(dy, 1 - dy)));
      }
      gap = std::max(gap, nearest);
    }
  return gap;
}

TEST(Points, MaximalPoissonDiskHasNPointsAtItsRadiusAndNoRoomForAnother) {
  // Every realization: exactly n points, none closer than the returned radius r, and no location of a 256×256
  // check grid r or more from all of them (maximality). The radius is near the saturation density's for n.
  for (int n : {1, 2, 5, 64, 200}) {
    SCOPED_TRACE("n " + std::to_string(n));
    const SamplerRun run = makeRun("poisson.maximal", n, 21);
    const PointSet set = generatePoints(run, 0, 3);
    ASSERT_EQ(set.xy.size(), std::size_t(2 * 3 * n));
    for (int r = 0; r < 3; ++r) {
      std::vector<std::uint32_t> points(2 * std::size_t(n));
      const double radius = maximalPoissonDisk(run, std::uint32_t(r), points.data());
      EXPECT_TRUE(std::equal(points.begin(), points.end(), set.xy.begin() + 2 * std::ptrdiff_t(r) * n));
      EXPECT_GE(closestPair(set, r), radius * (1 - 1e-12)) << "realization " << r;  // 2 for one point
      EXPECT_LT(largestGap(set, r, 256), radius) << "realization " << r;
      EXPECT_NEAR(radius / poissonMinDistance(n, kMaximalRelativeRadius), 1, n < 64 ? 0.3 : 0.1);
    }
  }
  // Dart throwing at ρ = 0.75 stops at n points with room left: the same check finds the gap.
  const PointSet darts = generatePoints(makeRun("poisson", 200, 21), 0, 1);
  EXPECT_GT(largestGap(darts, 0, 256), poissonMinDistance(200, 0.75));
}

TEST(Points, MaximalPoissonDiskIsAFunctionOfSeedAndRealization) {
  const SamplerRun run = makeRun("poisson.maximal", 100, 22);
  const PointSet all = generatePoints(run, 0, 3), again = generatePoints(run, 2, 1);
  EXPECT_EQ(generatePoints(run, 0, 3).xy, all.xy);
  EXPECT_TRUE(std::equal(again.xy.begin(), again.xy.end(), all.xy.begin() + 400));
  EXPECT_FALSE(std::equal(all.xy.begin(), all.xy.begin() + 200, all.xy.begin() + 200));
  EXPECT_NE(generatePoints(makeRun("poisson.maximal", 100, 23), 0, 3).xy, all.xy);
}

TEST(Points, SameSeedIsBitwiseEqualAndRealizationsDiffer) {
  for (const char* key : {"random", "ujitter", "jitter", "gjitter:0.1", "poisson"}) {
    SCOPED_TRACE(key);
    const SamplerRun run = makeRun(key, 64, 15);
    const PointSet a = generatePoints(run, 0, 3), b = generatePoints(run, 0, 3);
    EXPECT_EQ(a.xy, b.xy);
    const std::vector<std::uint32_t> r0(a.xy.begin(), a.xy.begin() + 128), r1(a.xy.begin() + 128, a.xy.begin() + 256);
    EXPECT_NE(r0, r1);
    const PointSet other = generatePoints(makeRun(key, 64, 16), 0, 3);
    EXPECT_NE(other.xy, a.xy);  // another seed, another set
  }
  // The grid is deterministic: every realization and every seed gives the same points.
  const PointSet g = generatePoints(makeRun("grid", 64, 17), 0, 2), h = generatePoints(makeRun("grid", 64, 18), 0, 1);
  EXPECT_TRUE(std::equal(h.xy.begin(), h.xy.end(), g.xy.begin()));
  EXPECT_TRUE(std::equal(h.xy.begin(), h.xy.end(), g.xy.begin() + 128));
}

TEST(Points, RealizationBlocksAreIndependentOfHowTheyAreSplit) {
  // Counter-based: realization 5 is a function of (seed, 5) alone, so runs can be split across
  // batches/devices.
  for (const char* key : {"random", "grid", "ujitter", "jitter", "gjitter:0.3", "poisson"}) {
    SCOPED_TRACE(key);
    const SamplerRun run = makeRun(key, 100, 19);
    const PointSet all = generatePoints(run, 0, 6), five = generatePoints(run, 5, 1);
    ASSERT_EQ(five.realizations, 1);
    ASSERT_EQ(five.xy.size(), 200u);
    const std::vector<std::uint32_t> tail(all.xy.begin() + 5 * 200, all.xy.end());
    EXPECT_EQ(five.xy, tail);
    const PointSet mid = generatePoints(run, 2, 3);
    EXPECT_TRUE(std::equal(mid.xy.begin(), mid.xy.end(), all.xy.begin() + 2 * 200));
  }
}

}  // namespace
}  // namespace stochspec
