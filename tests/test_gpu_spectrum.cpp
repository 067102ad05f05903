// The spectrum pipeline on the Vulkan device (lavapipe in CI) against the fp64 CPU reference over every
// frequency, against closed forms (DC, the regular grid, white noise, uniform and Gaussian jitter), and for
// determinism (seeds, batching). The validation layer is on; any message it emits fails the test.
#include <gtest/gtest.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <complex>
#include <cstdint>
#include <cstring>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include "common/error.h"
#include "gpu_fixture.h"
#include "samplers/cpu_samplers.h"
#include "samplers/gpu_samplers.h"
#include "spectrum/check.h"
#include "spectrum/gpu_spectrum.h"
#include "spectrum/nufft.h"
#include "spectrum/reference.h"
#include "vk/context.h"

namespace stochspec {
namespace {

constexpr double kPi = std::numbers::pi;

class Gpu : public GpuTest {
 protected:
  static SpectrumResult compute(const SamplerRun& run, int k, int m, int batch = 0, bool keepAll = false) {
    SpectrumOptions o;
    o.k = k;
    o.realizations = m;
    o.batch = batch;
    o.keepAllPoints = keepAll;
    return computeSpectrum(*ctx_, run, o);
  }
};

// Shape and basic sanity of a result: sizes, finite values, non-negative moments.
void expectWellFormed(const SpectrumStats& s, int k, int n, int m) {
  ASSERT_EQ(s.k, k);
  ASSERT_EQ(s.n, n);
  ASSERT_EQ(s.realizations, m);
  const std::size_t cells = std::size_t(k) * std::size_t(k);
  for (const auto* c : {&s.meanRe, &s.meanIm, &s.amplitude, &s.periodogram, &s.variance}) ASSERT_EQ(c->size(), cells);
  int bad = 0;
  for (std::size_t i = 0; i < cells; ++i) {
    // One realization has no variance: NaN, by definition, everywhere.
    const bool varianceOk = m < 2 ? std::isnan(s.variance[i]) : std::isfinite(s.variance[i]) && s.variance[i] >= 0;
    const bool ok = std::isfinite(s.meanRe[i]) && std::isfinite(s.meanIm[i]) && std::isfinite(s.periodogram[i]) &&
                    varianceOk && s.periodogram[i] >= 0 && s.amplitude[i] >= 0;
    if (!ok && bad++ < 5)
      ADD_FAILURE() << "pixel " << i << ": mean (" << s.meanRe[i] << ", " << s.meanIm[i] << ") periodogram "
                    << s.periodogram[i] << " variance " << s.variance[i];
  }
  EXPECT_EQ(bad, 0) << "pixels with a non-finite value or a negative moment";
}

// Index of the first element where two channels differ bitwise, or −1.
long firstDifference(const std::vector<double>& a, const std::vector<double>& b) {
  if (a.size() != b.size()) return 0;
  for (std::size_t i = 0; i < a.size(); ++i)
    if (std::memcmp(&a[i], &b[i], sizeof(double)) != 0) return long(i);
  return -1;
}

void expectBitwiseEqual(const SpectrumStats& a, const SpectrumStats& b) {
  EXPECT_EQ(firstDifference(a.meanRe, b.meanRe), -1) << "mean.re";
  EXPECT_EQ(firstDifference(a.meanIm, b.meanIm), -1) << "mean.im";
  EXPECT_EQ(firstDifference(a.amplitude, b.amplitude), -1) << "amplitude";
  EXPECT_EQ(firstDifference(a.periodogram, b.periodogram), -1) << "periodogram";
  EXPECT_EQ(firstDifference(a.variance, b.variance), -1) << "variance";
}

// Every frequency of `gpu` against `ref`: mean within `meanTol` (complex modulus of the difference),
// periodogram and variance within momentTol·max(1, |ref|). Reports the worst frequencies, not 262 144 lines.
void expectMatchesReference(const SpectrumStats& gpu, const SpectrumStats& ref, double meanTol, double momentTol) {
  ASSERT_EQ(gpu.k, ref.k);
  const int k = ref.k, half = k / 2;
  double worstMean = 0, worstPer = 0, worstVar = 0;
  std::string atMean, atPer, atVar;
  long violations = 0;
  for (int wy = -half; wy < half; ++wy)
    for (int wx = -half; wx < half; ++wx) {
      const std::size_t i = ref.index(wx, wy);
      const double mean = std::hypot(gpu.meanRe[i] - ref.meanRe[i], gpu.meanIm[i] - ref.meanIm[i]);
      const double per = std::abs(gpu.periodogram[i] - ref.periodogram[i]) / std::max(1.0, ref.periodogram[i]);
      const double var = std::abs(gpu.variance[i] - ref.variance[i]) / std::max(1.0, ref.variance[i]);
      const std::string w = "(" + std::to_string(wx) + ", " + std::to_string(wy) + ")";
      if (mean > worstMean) worstMean = mean, atMean = w;
      if (per > worstPer) worstPer = per, atPer = w;
      if (var > worstVar) worstVar = var, atVar = w;
      violations += mean > meanTol || per > momentTol || var > momentTol;
    }
  EXPECT_LE(worstMean, meanTol) << "worst mean error at ω = " << atMean;
  EXPECT_LE(worstPer, momentTol) << "worst periodogram error at ω = " << atPer;
  EXPECT_LE(worstVar, momentTol) << "worst variance error at ω = " << atVar;
  EXPECT_EQ(violations, 0) << "frequencies out of tolerance, of " << long(k) * k;
}

// Largest toroidal distance between corresponding coordinates of two point sets.
double maxPointDistance(const PointSet& a, const PointSet& b) {
  double worst = 0;
  for (std::size_t i = 0; i < a.xy.size() && i < b.xy.size(); ++i)
    worst = std::max(worst, std::abs(double(std::int32_t(a.xy[i] - b.xy[i]))) * 0x1p-32);
  return worst;
}

bool isAlias(int wx, int wy, int side) { return wx % side == 0 && wy % side == 0; }

// ---- the device against the fp64 reference at every frequency ---------------------------------------------

// gtest names allow only [A-Za-z0-9_]: "gjitter:0.1" → "gjitter_0_1".
std::string testNameOf(const ::testing::TestParamInfo<std::string>& param) {
  std::string name = param.param;
  for (char& c : name)
    if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
  return name;
}

class GpuVsReference : public Gpu, public ::testing::WithParamInterface<std::string> {};

TEST_P(GpuVsReference, PointsAndEveryFrequencyOfA512GridMatchTheFp64Reference) {
  const int n = 256, m = 4, k = 512;
  const SamplerRun run = makeRun(GetParam(), n, 2024);
  const SpectrumResult res = compute(run, k, m, 0, true);
  expectWellFormed(res.stats, k, n, m);

  ASSERT_EQ(res.points.n, n);
  ASSERT_EQ(res.points.realizations, m);
  const PointSet twin = generatePoints(run, 0, m);
  ASSERT_EQ(res.points.xy.size(), twin.xy.size());
  EXPECT_TRUE(res.points.xy == twin.xy) << "device points differ from the CPU twin (max distance "
                                        << maxPointDistance(res.points, twin) << ")";

  // The reference spectrum of the points the device used: this isolates the spectrum stage.
  const SpectrumStats ref = referenceStats(res.points, k);
  expectMatchesReference(res.stats, ref, kMeanTolerance, kMomentTolerance);

  SpectrumOptions o;
  o.k = k;
  o.realizations = m;
  const CheckResult check = checkAgainstCpu(run, o, res);  // the built-in check must agree that this passes
  EXPECT_TRUE(check.passed) << (check.failures.empty() ? "" : check.failures.front());
}

INSTANTIATE_TEST_SUITE_P(Samplers, GpuVsReference,
                         ::testing::Values("random", "grid", "ujitter", "jitter", "gjitter:0.1", "poisson",
                                           "bjitter:0.3", "ugjitter:1,0.25", "ugjitter:0.5,0", "rotgrid", "sobol.owen",
                                           "halton", "hammersley", "lhs", "sobol", "sobol.skip", "sobol.shift",
                                           "sobol.lms", "gjitter.unit.clamp:0.2", "bjitter.clamp:1",
                                           "bjitter.radial:0.7", "bjitter.n.radial:6", "poisson.maximal"),
                         testNameOf);

// The clamped border on the device: the points are the CPU twin's bit for bit, every coordinate is the wrapped
// key's or on the border (0 or 1 − 2⁻³²), and the border holds the offset's mass beyond it: per axis and side,
// M·Σ_cells P(c + ψ < 0) coordinates (c the cell centre; the far side is the mirror image), within 5 binomial SDs.
TEST_F(Gpu, ClampedJitterPilesTheOffsetsBeyondTheSquareOnItsBorder) {
  const int n = 64, k = 8, m = 256;
  for (const char* key : {"gjitter.clamp:2", "bjitter.clamp:1.5", "gjitter.unit.radial.clamp:0.2"}) {
    SCOPED_TRACE(key);
    const SamplerRun run = makeRun(key, n, 77);
    SamplerRun wrappedRun = run;
    wrappedRun.spec.clamp = false;
    const PointSet points = samplePoints(*ctx_, run, m), wrapped = samplePoints(*ctx_, wrappedRun, m);
    ASSERT_TRUE(points.xy == generatePoints(run, 0, m).xy) << "device points differ from the CPU twin";
    const double s = samplerJitterScale(run);  // per axis, in units of the square
    double mean = 0, variance = 0;
    for (int i = 0; i < k; ++i) {
      const double c = (i + 0.5) / k;
      const double p = run.spec.family == Family::gjitter ? 0.5 * std::erfc(c / (s * std::numbers::sqrt2))
                                                          : std::clamp((s - c) / (2 * s), 0.0, 1.0);
      mean += p * k * m, variance += p * (1 - p) * k * m;  // k samples of each column per realization
    }
    ASSERT_GT(mean, 50.0);  // a test of the pile-up, not of its absence
    long low[2] = {0, 0}, high[2] = {0, 0}, other = 0;
    for (std::size_t i = 0; i < points.xy.size(); ++i) {
      const std::uint32_t u = points.xy[i];
      low[i % 2] += u == 0, high[i % 2] += u == 0xffffffffu;
      other += u != 0 && u != 0xffffffffu && u != wrapped.xy[i];
    }
    EXPECT_EQ(other, 0);
    for (int axis = 0; axis < 2; ++axis) {
      EXPECT_NEAR(double(low[axis]), mean, 5 * std::sqrt(variance)) << "axis " << axis << " at 0";
      EXPECT_NEAR(double(high[axis]), mean, 5 * std::sqrt(variance)) << "axis " << axis << " at 1 − 2⁻³²";
    }
  }
}

// Grid sizes around the tiling (tiles of 4 × 8 over K/2 + 1 rows and columns) and the mirrors (±ωx from one
// sum, then S(−ω) = conj S(ω)), with N = 100: not a whole number of 16-sample blocks (the tables are padded with
// zero phasors) and a non-power-of-two stratum count, so the device's 64-bit stratum arithmetic is exercised.
class GpuGridSizes : public Gpu, public ::testing::WithParamInterface<int> {};

TEST_P(GpuGridSizes, MatchTheReferenceAtEveryFrequency) {
  const int k = GetParam(), n = 100, m = 3;
  for (const char* key : {"jitter", "random"}) {
    const SamplerRun run = makeRun(key, n, 31);
    // Every mode with an exact phase: fp64 is the one with 2 phasors per table pack and fp64 stores.
    for (Precision precision : {Precision::exact32, Precision::exact32acc64, Precision::fp64}) {
      if (needsFloat64(precision) && !ctx_->info.float64) continue;
      SCOPED_TRACE(std::string(key) + " " + precisionName(precision));
      SpectrumOptions o;
      o.k = k;
      o.realizations = m;
      o.precision = precision;
      o.keepAllPoints = true;
      const SpectrumResult res = computeSpectrum(*ctx_, run, o);
      expectWellFormed(res.stats, k, n, m);
      EXPECT_TRUE(res.points.xy == generatePoints(run, 0, m).xy);
      expectMatchesReference(res.stats, referenceStats(res.points, k), kMeanTolerance, kMomentTolerance);
    }
  }
}

INSTANTIATE_TEST_SUITE_P(K, GpuGridSizes, ::testing::Values(2, 4, 6, 130, 258));

// N = 300 is one full chunk of 256 points and one of 44, whose tables are padded to 48 rows of zero phasors: the
// padding must add nothing, and the second chunk's sums must join the first's.
TEST_F(Gpu, ChunksThatEndInsideABlockMatchTheReference) {
  const int k = 64, n = 300, m = 3;
  const SpectrumResult res = compute(makeRun("random", n, 37), k, m, 0, true);
  expectWellFormed(res.stats, k, n, m);
  expectMatchesReference(res.stats, referenceStats(res.points, k), kMeanTolerance, kMomentTolerance);
}

// Each frequency's sum runs over the samples in the same order whatever the workgroup shape, so the width of the
// outer product's workgroups (a specialization constant) cannot change a single bit.
TEST_F(Gpu, WorkgroupWidthDoesNotChangeTheResult) {
  const SamplerRun run = makeRun("jitter", 256, 12);
  SpectrumOptions o;
  o.k = 128;
  o.realizations = 3;
  const SpectrumStats automatic = computeSpectrum(*ctx_, run, o).stats;
  for (int lanes : {1, 8, 32, 128}) {  // automatic is 64
    o.lanes = lanes;
    const SpectrumStats s = computeSpectrum(*ctx_, run, o).stats;
    EXPECT_EQ(s.meanRe, automatic.meanRe) << lanes << " lanes";
    EXPECT_EQ(s.meanIm, automatic.meanIm) << lanes << " lanes";
    EXPECT_EQ(s.variance, automatic.variance) << lanes << " lanes";
  }
}

// Nor can the tile's width (fp64's is 4 columns, the other modes' 8).
TEST_F(Gpu, TileWidthDoesNotChangeTheResult) {
  const SamplerRun run = makeRun("jitter", 256, 12);
  for (const Precision precision : {Precision::exact32acc64, Precision::fp64}) {
    SpectrumOptions o;
    o.k = 128;
    o.realizations = 3;
    o.precision = precision;
    const SpectrumStats automatic = computeSpectrum(*ctx_, run, o).stats;
    for (int cols : {4, 8, 12}) {
      o.tileCols = cols;
      const SpectrumStats s = computeSpectrum(*ctx_, run, o).stats;
      EXPECT_EQ(s.meanRe, automatic.meanRe) << precisionName(precision) << ", " << cols << " columns";
      EXPECT_EQ(s.meanIm, automatic.meanIm) << precisionName(precision) << ", " << cols << " columns";
      EXPECT_EQ(s.variance, automatic.variance) << precisionName(precision) << ", " << cols << " columns";
    }
  }
}

// ---- closed forms
// ------------------------------------------------------------------------------------------

TEST_F(Gpu, DcIsOneWithZeroVariance) {
  // |S(0) − 1| ≤ 1e-6 and 0 ≤ V(0) ≤ 1e-12 (hard case 1), also for N that is not a power of two.
  const int k = 16, m = 5;
  for (const auto& [key, n] : std::vector<std::pair<std::string, int>>{
           {"random", 100}, {"jitter", 100}, {"ujitter", 49}, {"gjitter:0.3", 64}, {"poisson", 100}, {"grid", 9}}) {
    SCOPED_TRACE(key);
    const SpectrumResult res = compute(makeRun(key, n, 41), k, m);
    expectWellFormed(res.stats, k, n, m);
    const std::size_t dc = res.stats.index(0, 0);
    EXPECT_NEAR(res.stats.meanRe[dc], 1.0, 1e-6);
    EXPECT_NEAR(res.stats.meanIm[dc], 0.0, 1e-6);
    EXPECT_GE(res.stats.variance[dc], 0.0);
    EXPECT_LE(res.stats.variance[dc], 1e-12);
    EXPECT_NEAR(res.stats.periodogram[dc], n, 1e-6 * n);
  }
}

TEST_F(Gpu, RegularGridIsSignedOneAtTheAliasesZeroElsewhereWithZeroVariance) {
  // 16×16 centred grid: S(16a, 16b) = (−1)^(a+b) (every term is exp(−πi(a+b))), S = 0 off the aliases.
  // The grid is deterministic, so every realization gives the same spectrum and V is exactly 0.
  const int g = 16, n = g * g, k = 512, m = 3;
  const SpectrumResult res = compute(makeRun("grid", n, 51), k, m);
  expectWellFormed(res.stats, k, n, m);
  const SpectrumStats& s = res.stats;
  double worstAlias = 0, worstElsewhere = 0;
  long nonZeroVariance = 0;
  for (int wy = -k / 2; wy < k / 2; ++wy)
    for (int wx = -k / 2; wx < k / 2; ++wx) {
      const std::size_t i = s.index(wx, wy);
      if (isAlias(wx, wy, g)) {
        const double sign = (wx / g + wy / g) % 2 == 0 ? 1.0 : -1.0;
        worstAlias = std::max({worstAlias, std::hypot(s.meanRe[i] - sign, s.meanIm[i]), std::abs(s.amplitude[i] - 1)});
        EXPECT_NEAR(s.periodogram[i], n, 1e-4 * n);
      } else {
        worstElsewhere = std::max(worstElsewhere, s.amplitude[i]);
      }
      nonZeroVariance += s.variance[i] != 0.0;
    }
  EXPECT_LE(worstAlias, 2e-6);
  EXPECT_LT(worstElsewhere, 2e-6);
  EXPECT_EQ(nonZeroVariance, 0);
}

TEST_F(Gpu, WhiteNoiseHasUnitPeriodogramAndVariance) {
  // Uniform random points, ω ≠ 0: E[N|S|²] = 1, Var(N|S|²) = 1 − 1/N ≤ 1, and N|S(ω)|², N|S(ω′)|² are
  // uncorrelated unless ω′ = ±ω (fourth moments of the phasors). So over the H = ((K−1)² − 1)/2 half-plane
  // frequencies with a mirror in the grid, the mean periodogram has standard error ≤ 1/√(M·H), and the mean
  // of N·V (unbiased, E = 1, ≈ Gamma with shape M − 1) ≤ 1/√((M − 1)·H); we allow 6 of them. Per frequency we
  // also bound outliers at 7/√M (Gamma tail ≈ 1e-9 there), and |⟨S⟩|²·N·M ≈ Exp(1) below 30.
  const int n = 256, m = 400, k = 64, half = k / 2;
  const SpectrumResult res = compute(makeRun("random", n, 61), k, m);
  expectWellFormed(res.stats, k, n, m);
  const SpectrumStats& s = res.stats;
  double sumP = 0, sumV = 0;
  long h = 0, outliers = 0;
  for (int wy = -half; wy < half; ++wy)
    for (int wx = -half; wx < half; ++wx) {
      if (wx == 0 && wy == 0) continue;
      const std::size_t i = s.index(wx, wy);
      const bool outlier = std::abs(s.periodogram[i] - 1) > 7 / std::sqrt(m) ||
                           std::abs(s.variance[i] - 1) > 7 / std::sqrt(m - 1) ||
                           s.amplitude[i] * s.amplitude[i] * n * m > 30;
      if (outlier && outliers++ < 5)
        ADD_FAILURE() << "ω = (" << wx << ", " << wy << "): periodogram " << s.periodogram[i] << " variance "
                      << s.variance[i] << " amplitude " << s.amplitude[i];
      const bool inHalfPlane = wy > 0 || (wy == 0 && wx > 0);
      if (inHalfPlane && wx > -half) sumP += s.periodogram[i], sumV += s.variance[i], ++h;
    }
  EXPECT_EQ(outliers, 0);
  ASSERT_EQ(h, ((k - 1) * (k - 1) - 1) / 2);
  EXPECT_NEAR(sumP / double(h), 1.0, 6 / std::sqrt(double(m) * double(h)));
  EXPECT_NEAR(sumV / double(h), 1.0, 6 / std::sqrt(double(m - 1) * double(h)));
}

TEST_F(Gpu, UniformJitterSharesTheGridsPeriodogramButNotItsExpectedSpectrum) {
  // Subr & Kautz §2.4: a toroidal shift t changes only the phase, S_t(ω) = exp(−2πi ω·t)·S(ω), so ⟨|S|²⟩ is
  // the grid's (N at the aliases, 0 elsewhere) while ⟨S⟩ at an alias ≠ 0 averages unit phasors of uniform
  // phase: |⟨S⟩|²·M ≈ Exp(1), below 30 (and below the grid's 1 by far). k = 16 divides 2³²: the shift is
  // exact.
  const int g = 16, n = g * g, k = 64, half = k / 2, m = 400;
  const SpectrumResult grid = compute(makeRun("grid", n, 71), k, 2);
  const SpectrumResult uj = compute(makeRun("ujitter", n, 71), k, m);
  expectWellFormed(grid.stats, k, n, 2);
  expectWellFormed(uj.stats, k, n, m);
  const SpectrumStats &a = grid.stats, &b = uj.stats;
  for (int wy = -half; wy < half; ++wy)
    for (int wx = -half; wx < half; ++wx) {
      SCOPED_TRACE("ω = (" + std::to_string(wx) + ", " + std::to_string(wy) + ")");
      const std::size_t i = a.index(wx, wy);
      EXPECT_NEAR(b.periodogram[i], a.periodogram[i], kMomentTolerance * std::max(1.0, a.periodogram[i]));
      if (!isAlias(wx, wy, g)) {
        EXPECT_LT(b.amplitude[i], 2e-6);
      } else if (wx == 0 && wy == 0) {
        EXPECT_NEAR(b.amplitude[i], 1.0, 1e-6);
      } else {
        EXPECT_NEAR(a.amplitude[i], 1.0, 2e-6);                  // the grid: |⟨S⟩| = 1
        EXPECT_NEAR(b.periodogram[i], n, kMomentTolerance * n);  // uniform jitter: ⟨|S|²⟩ = 1 …
        EXPECT_LT(b.amplitude[i] * b.amplitude[i] * m, 30.0);    // … but ⟨S⟩ → 0
      }
    }
}

TEST_F(Gpu, UniformJitterIsAUnitPhasorAtTheAliases) {
  // One realization of a 64×64 grid shifted by d (exact in fixed point: 64 divides 2³²): at ω = 64·(a, b)
  // every term has the same phase, so S(ω) = exp(−2πi ω·d) exactly, |S|² = 1 (hard case 5), with N = 4096
  // identical terms in the sum — the case where rounding in the device's sum does not average out.
  const int g = 64, n = g * g, k = 256, half = k / 2;
  const SpectrumResult res = compute(makeRun("ujitter", n, 121), k, 1, 0, true);
  expectWellFormed(res.stats, k, n, 1);
  const std::uint32_t dx = res.points.x(0, 0), dy = res.points.y(0, 0);  // sample 0: stratum (0, 0)
  ASSERT_EQ(res.points.x(0, n - 1), dx + std::uint32_t(g - 1) * (1u << 26));
  const SpectrumStats& s = res.stats;
  for (int wy = -half; wy < half; wy += g)
    for (int wx = -half; wx < half; wx += g) {
      SCOPED_TRACE("ω = (" + std::to_string(wx) + ", " + std::to_string(wy) + ")");
      const std::size_t i = s.index(wx, wy);
      const double turns = std::fmod(wx * toUnit(dx) + wy * toUnit(dy), 1.0);
      const std::complex<double> exact = std::polar(1.0, -2 * kPi * turns);
      ASSERT_LE(std::abs(directSpectrum(res.points, 0, wx, wy) - exact), 1e-12);  // the closed form is right
      EXPECT_LE(std::abs(std::complex<double>(s.meanRe[i], s.meanIm[i]) - exact), kMeanTolerance);
      EXPECT_NEAR(s.periodogram[i] / n, 1.0, 2 * kMeanTolerance);
    }
}

TEST_F(Gpu, GaussianJitterMatchesTheClosedForm) {
  // Centres c_j plus iid N(0, σ²) offsets, σ = 0.2·spacing: with φ(ω) = exp(−2π²σ²|ω|²),
  // ⟨S⟩ = S_grid(ω)·φ(ω) and V(S) = (1 − φ²)/N, i.e. N·V = −expm1(−4π²σ²|ω|²) (hard case 6).
  // Per frequency: |⟨S⟩ − expected|² ≤ 36·V/M (6 standard errors of the complex mean); the sample variance's
  // relative standard error is ≤ √(2/(M − 1)), also allowed 6 times.
  const int g = 16, n = g * g, k = 64, half = k / 2, m = 400;
  const double sigma = 0.2 / g;
  const SpectrumResult res = compute(makeRun("gjitter:0.2", n, 81), k, m);
  expectWellFormed(res.stats, k, n, m);
  const SpectrumStats& s = res.stats;
  long bad = 0;
  for (int wy = -half; wy < half; ++wy)
    for (int wx = -half; wx < half; ++wx) {
      const std::size_t i = s.index(wx, wy);
      const double w2 = double(wx * wx + wy * wy);
      const double phi = std::exp(-2 * kPi * kPi * sigma * sigma * w2);
      const double nv = -std::expm1(-4 * kPi * kPi * sigma * sigma * w2);
      const double grid = isAlias(wx, wy, g) ? ((wx / g + wy / g) % 2 == 0 ? 1.0 : -1.0) : 0.0;
      const double meanErr = std::hypot(s.meanRe[i] - grid * phi, s.meanIm[i]);
      const bool ok = meanErr <= 6 * std::sqrt(nv / n / m) + 2e-6 &&
                      std::abs(s.variance[i] - nv) <= 6 * std::sqrt(2.0 / (m - 1)) * nv + 1e-6;
      if (!ok && bad++ < 5)
        ADD_FAILURE() << "ω = (" << wx << ", " << wy << "): mean (" << s.meanRe[i] << ", " << s.meanIm[i]
                      << ") expected " << grid * phi << "; N·V " << s.variance[i] << " expected " << nv;
    }
  EXPECT_EQ(bad, 0);
}

TEST_F(Gpu, GaussianJitterWithZeroSigmaIsTheGridBitwise) {
  // Hard case 7: σ = 0 exactly gives the grid, with no NaN from the Box–Muller logarithm.
  const int n = 256, k = 64, m = 2;
  const SpectrumResult grid = compute(makeRun("grid", n, 91), k, m, 0, true);
  const SpectrumResult zero = compute(makeRun("gjitter:0", n, 91), k, m, 0, true);
  EXPECT_TRUE(zero.points.xy == grid.points.xy);
  expectWellFormed(zero.stats, k, n, m);
  expectBitwiseEqual(zero.stats, grid.stats);
}

// ---- determinism
// -------------------------------------------------------------------------------------------

TEST_F(Gpu, SameSeedIsBitwiseIdenticalAndBatchingDoesNotChangeTheResult) {
  const int n = 64, k = 64, m = 5;
  for (const char* key : {"jitter", "poisson"}) {  // device sampler and host sampler paths
    SCOPED_TRACE(key);
    // Seeds 103/104: poisson:0.75 jams on some seeds at n = 64 (see Points.PoissonWithTheDefaultRadius…).
    const SamplerRun run = makeRun(key, n, 103);
    const SpectrumResult a = compute(run, k, m), b = compute(run, k, m);
    EXPECT_EQ(a.batch, m);  // automatic: everything in one submission
    expectWellFormed(a.stats, k, n, m);
    expectBitwiseEqual(a.stats, b.stats);
    for (int batch : {1, 2, 3}) {
      SCOPED_TRACE("batch " + std::to_string(batch));
      const SpectrumResult c = compute(run, k, m, batch, true);
      EXPECT_EQ(c.batch, batch);
      expectBitwiseEqual(a.stats, c.stats);
      EXPECT_TRUE(c.points.xy == generatePoints(run, 0, m).xy);  // every batch's points kept, in order
    }
    const SpectrumResult other = compute(makeRun(key, n, 104), k, m);
    EXPECT_NE(firstDifference(a.stats.periodogram, other.stats.periodogram), -1) << "another seed, same result";
  }
}

// A dimension of a dispatch holds at most 65 535 workgroups; beyond that the host splits the workgroups over two
// dimensions and the shader numbers them back consecutively. K = 1024 in exact32 fits 15 realizations in a batch
// (64 MiB of fp32 spectra), and with one lane per workgroup the outer product then needs 15·129·65 = 125 775
// workgroups: split. In batches of 2 with 64 lanes it needs 263. Same bits either way.
TEST_F(Gpu, OuterProductSplitBeyond65535WorkgroupsGivesTheSameBits) {
  const int n = 64, k = 1024, m = 15;
  const SamplerRun run = makeRun("random", n, 131);
  SpectrumOptions o;
  o.k = k;
  o.realizations = m;
  o.precision = Precision::exact32;
  o.lanes = 1;
  const SpectrumResult split = computeSpectrum(*ctx_, run, o);
  ASSERT_EQ(split.batch, m);
  o.lanes = 0;
  o.batch = 2;
  const SpectrumResult unsplit = computeSpectrum(*ctx_, run, o);
  expectWellFormed(split.stats, k, n, m);
  expectBitwiseEqual(split.stats, unsplit.stats);
}

// A grid whose state, spectra or NUFFT fine grids exceed the device's storage-buffer range (K = 4096 on lavapipe)
// is computed in bands of frequency rows, and the NUFFT's fine grid in bands of rows and column segments
// (VkFFT's multi-buffer layout). With a small storageLimit K = 64 takes every such path: the same bits as one band,
// in every precision mode, direct and NUFFT.
TEST_F(Gpu, BandsOfRowsAndSegmentedFineGridsGiveTheSameBits) {
  const int n = 40, k = 64, m = 3;
  const SamplerRun run = makeRun("random", n, 141);
  for (const Precision precision : {Precision::exact32, Precision::exact32acc64, Precision::fp64})
    for (const Method method : {Method::direct, Method::nufft}) {
      SCOPED_TRACE(std::string(precisionName(precision)) + " " + methodName(method));
      SpectrumOptions o;
      o.k = k;
      o.realizations = m;
      o.precision = precision;
      o.method = method;
      o.tolerance = precision == Precision::fp64 ? 1e-12 : 1e-6;
      o.upsampling = Upsampling::two, o.nufftFp32 = true;  // the layouts below are of nf = 128
      const SpectrumResult whole = computeSpectrum(*ctx_, run, o);
      o.storageLimit = 32 << 10;  // state 33 rows × 65 × 16 or 32 B: 2 or 3 bands; fine grid 128²: 4 or 8 bands
      const SpectrumResult banded = computeSpectrum(*ctx_, run, o);
      EXPECT_EQ(whole.bands, 1);
      EXPECT_GT(banded.bands, 1);
      if (method == Method::nufft) {
        EXPECT_EQ(banded.batch, 1);
        EXPECT_EQ(banded.nufftLayout.bandRows, precision == Precision::fp64 ? 16 : 32);
        EXPECT_EQ(banded.nufftLayout.segments, precision == Precision::fp64 ? 4 : 2);
      }
      EXPECT_TRUE(whole.state.values == banded.state.values) << "the fp64 Welford state differs";
      expectBitwiseEqual(whole.stats, banded.stats);
    }
}

TEST_F(Gpu, MoreRealizationsThanOneBatchHolds) {
  // 70 > 64, the largest automatic batch: the Welford state must carry across submissions.
  const int n = 16, k = 16, m = 70;
  const SamplerRun run = makeRun("random", n, 111);
  const SpectrumResult a = compute(run, k, m, 0, true), b = compute(run, k, m, 7);
  EXPECT_LT(a.batch, m);
  expectWellFormed(a.stats, k, n, m);
  expectBitwiseEqual(a.stats, b.stats);
  ASSERT_EQ(a.points.realizations, m);
  expectMatchesReference(a.stats, referenceStats(a.points, k), kMeanTolerance, kMomentTolerance);
}

// A Vulkan failure names the call and the result; running out of memory has its own code and says what to do.
TEST(VulkanErrors, NameTheCallAndSeparateOutOfMemory) {
  const auto failure = [](VkResult result) {
    try {
      vk::check(result, "vkAllocateMemory");
    } catch (const Error& e) {
      return std::make_pair(e.code(), std::string(e.what()));
    }
    return std::make_pair(Exit::ok, std::string());
  };
  EXPECT_EQ(failure(VK_SUCCESS).first, Exit::ok);
  for (VkResult oom : {VK_ERROR_OUT_OF_DEVICE_MEMORY, VK_ERROR_OUT_OF_HOST_MEMORY}) {
    const auto [code, message] = failure(oom);
    EXPECT_EQ(code, Exit::outOfMemory);
    EXPECT_NE(message.find("vkAllocateMemory failed (" + std::string(vk::resultName(oom))), std::string::npos)
        << message;
    EXPECT_NE(message.find("smaller K, N or batch"), std::string::npos) << message;
  }
  const auto [code, message] = failure(VK_ERROR_DEVICE_LOST);
  EXPECT_EQ(code, Exit::noDevice);
  EXPECT_NE(message.find("vkAllocateMemory failed (VK_ERROR_DEVICE_LOST -4)"), std::string::npos) << message;
}

}  // namespace
}  // namespace stochspec
