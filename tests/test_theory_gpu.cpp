// Spectra measured on the Vulkan device (lavapipe in CI) against the exact closed forms of host/theory: ⟨S⟩ on
// every alias and N·V on every ring, for Gaussian, box and uniform+Gaussian jitter, within bounds derived from
// M (below); hard case 6 end to end down to σ = 1e-6; hard case 7 (σ = 0 is the grid, bitwise).
#include <gtest/gtest.h>

#include <cctype>
#include <cmath>
#include <complex>
#include <cstdio>
#include <cstring>
#include <map>
#include <string>
#include <vector>

#include "gpu_fixture.h"
#include "theory/jitter_theory.h"

namespace stochspec {
namespace {

class TheoryGpu : public GpuTest {
 protected:
  static SpectrumResult compute(const SamplerRun& run, int k, int m, bool keepAll = false) {
    SpectrumOptions o;
    o.k = k;
    o.realizations = m;
    o.keepAllPoints = keepAll;
    return computeSpectrum(*ctx_, run, o);
  }
};

int positiveMod(int a, int k) { return ((a % k) + k) % k; }

// The statistical bounds, from M realizations:
// - Mean. ⟨S⟩^ is the mean of M independent S, so e = ⟨S⟩^ − ⟨S⟩ has E|e|² = V(S)/M with V(S) = V(Re) + V(Im)
//   = (N·V)/N, and is close to complex Gaussian (each S is a sum of N independent terms). Whatever the split
//   between Re and Im, P(|e| > z·√(V(S)/M)) ≤ P(|X| > z) for a standard normal X (the worst case puts all the
//   variance on one axis): z = 5 gives 6e-7 per alias. The device adds at most 2e-6 (its documented floor).
// - Variance. N·V̂ is the unbiased estimate; for complex Gaussian S with covariance (σre², σim², σre,im),
//   Var(N·V̂) = N²·2(σre⁴ + σim⁴ + 2σre,im²)/(M − 1) ≤ 2(N·V)²/(M − 1). S(ω) and S(ω′) are uncorrelated (in
//   covariance and pseudo-covariance) unless ω ∓ ω′ ≡ 0 (mod k), because the sum over the grid of
//   exp(−2πi(ω ∓ ω′)·c) vanishes otherwise; jointly Gaussian, they are then independent. Within such a class
//   (which holds −ω, equal by symmetry) errors may add up fully, so the ring mean of c frequencies has
//   sd ≤ √(Σ_class (Σ_i √(2/(M − 1))·N·V_i)²)/c; the ring mean is a sum of many terms, so z = 5 again. With a
//   common shift (ugjitter) the aliases are not Gaussian (S turns on a circle), but their estimate then varies
//   less than a Gaussian's (for a half circle E|S − ⟨S⟩|⁴ − V² = 0.15r⁴ against 2V² = 0.71r⁴): still a bound.
constexpr double kZ = 5;

void expectMatchesTheory(const SpectrumStats& s, const JitterModel& model) {
  const int k = s.k, half = k / 2, n = model.k * model.k, m = s.realizations;
  const double sdFactor = std::sqrt(2.0 / (m - 1));
  std::vector<double> sumMeasured(half), sumExact(half);
  std::vector<int> count(half);
  std::vector<std::map<int, double>> classSd(half);
  int badAliases = 0, aliases = 0;
  for (int wy = -half; wy < half; ++wy)
    for (int wx = -half; wx < half; ++wx) {
      const std::size_t i = s.index(wx, wy);
      const double nv = varianceN(model, wx, wy);
      if (gridSpectrum(model.k, wx, wy) != 0.0 && (wx != 0 || wy != 0)) {
        ++aliases;
        const std::complex<double> measured(s.meanRe[i], s.meanIm[i]);
        const double error = std::abs(measured - expectedSpectrum(model, wx, wy));
        const double bound = kZ * std::sqrt(nv / n / m) + 2e-6;
        if (error > bound && badAliases++ < 5)
          ADD_FAILURE() << "alias ω = (" << wx << ", " << wy << "): ⟨S⟩ = " << measured << ", exact "
                        << expectedSpectrum(model, wx, wy) << ", |error| " << error << " > " << bound;
      }
      const long r = std::lround(std::sqrt(double(wx * wx + wy * wy)));  // radialAverage's rings
      if (r < 1 || r >= half) continue;
      sumMeasured[r] += s.variance[i];
      sumExact[r] += nv;
      count[r] += 1;
      const int a = positiveMod(wx, model.k), b = positiveMod(wy, model.k);
      classSd[r][std::min(a * model.k + b, positiveMod(-a, model.k) * model.k + positiveMod(-b, model.k))] +=
          sdFactor * nv;
    }
  EXPECT_GT(aliases, 0);
  EXPECT_EQ(badAliases, 0) << "of " << aliases << " aliases";
  int badRings = 0;
  for (int r = 1; r < half; ++r) {
    double sumSquares = 0;
    for (const auto& [cls, sd] : classSd[r]) sumSquares += sd * sd;
    const double measured = sumMeasured[r] / count[r], exact = sumExact[r] / count[r];
    const double bound = kZ * std::sqrt(sumSquares) / count[r];
    if (!(std::abs(measured - exact) <= bound) && badRings++ < 5)
      ADD_FAILURE() << "ring " << r << ": ring mean of N·V " << measured << ", exact " << exact << ", bound " << bound;
  }
  EXPECT_EQ(badRings, 0) << "of " << half - 1 << " rings";
}

// gtest names allow only [A-Za-z0-9_].
std::string testNameOf(const ::testing::TestParamInfo<std::string>& param) {
  std::string name = param.param;
  for (char& c : name)
    if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
  return name;
}

class JitterAgainstTheory : public TheoryGpu, public ::testing::WithParamInterface<std::string> {};

TEST_P(JitterAgainstTheory, MeanOnTheAliasesAndVarianceOnTheRingsMatchTheExactForms) {
  const int n = 256, k = 128, m = 256;
  const SamplerRun run = makeRun(GetParam(), n, 4242);
  const auto model = jitterModel(run.spec, n);
  ASSERT_TRUE(model.has_value());
  expectMatchesTheory(compute(run, k, m).stats, *model);
}

INSTANTIATE_TEST_SUITE_P(Samplers, JitterAgainstTheory,
                         ::testing::Values("gjitter:0.05", "gjitter:0.1", "gjitter:0.25", "gjitter:0.5", "gjitter:1",
                                           "bjitter:0.05", "bjitter:0.1", "bjitter:0.25", "bjitter:0.5", "bjitter:1",
                                           "jitter", "ugjitter:0.5,0.25", "ugjitter:1,0.1",
                                           // the other readings of σ (docs/hypotheses.md): 1/N, the unit
                                           // square, a 2D radius (RMS length; a disc for the box)
                                           "gjitter.n:8", "gjitter.unit:0.01", "gjitter.radial:0.5", "bjitter.n:4",
                                           "bjitter.unit:0.02", "bjitter.radial:0.5", "bjitter.radial:1",
                                           "bjitter.unit.radial:0.05"),
                         testNameOf);

TEST_F(TheoryGpu, TinyGaussianJitterMeasuresTheExpm1Variance) {
  // Hard case 6 end to end: actual σ = 1e-2 … 1e-6 (the key's σ is 16 times that for N = 256). At 1e-6 the ring
  // variances are 4e-11·r², measured through the device's fp32 phasors and fp64 accumulators.
  const int n = 256, k = 64, m = 128;
  for (double s : {1e-2, 1e-4, 1e-6}) {
    SCOPED_TRACE("σ = " + std::to_string(s));
    char key[64];
    std::snprintf(key, sizeof key, "gjitter:%.17g", s * 16);
    const SamplerRun run = makeRun(key, n, 7);
    expectMatchesTheory(compute(run, k, m).stats, *jitterModel(run.spec, n));
  }
}

TEST_F(TheoryGpu, ZeroSigmaIsTheGridBitwiseAndItsTheoryExactly) {
  // Hard case 7: σ = 0 gives the grid's points bit for bit, no NaN, N·V ≡ 0 as the theory says, and |⟨S⟩| = 1 on
  // the aliases, 0 elsewhere (to the device's 2e-6).
  const int n = 256, k = 64, m = 3;
  const SpectrumResult grid = compute(makeRun("grid", n, 9), k, m, true);
  for (const char* key : {"gjitter:0", "bjitter:0", "ugjitter:0,0"}) {
    SCOPED_TRACE(key);
    const SamplerRun run = makeRun(key, n, 9);
    const SpectrumResult res = compute(run, k, m, true);
    EXPECT_TRUE(res.points.xy == grid.points.xy);
    const auto same = [](const std::vector<double>& a, const std::vector<double>& b) {
      return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0;
    };
    EXPECT_TRUE(same(res.stats.meanRe, grid.stats.meanRe) && same(res.stats.meanIm, grid.stats.meanIm) &&
                same(res.stats.periodogram, grid.stats.periodogram) && same(res.stats.variance, grid.stats.variance));
    const SpectrumStats theory = expectedStats(*jitterModel(run.spec, n), k);
    long bad = 0;
    for (std::size_t i = 0; i < theory.variance.size(); ++i) {
      bad += !std::isfinite(res.stats.amplitude[i]) || res.stats.variance[i] != 0.0 || theory.variance[i] != 0.0;
      bad += std::abs(res.stats.amplitude[i] - theory.amplitude[i]) > 2e-6;
    }
    EXPECT_EQ(bad, 0);
  }
}

}  // namespace
}  // namespace stochspec
