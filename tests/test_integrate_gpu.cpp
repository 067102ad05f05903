// The integration stage on the Vulkan device (lavapipe in CI): GPU estimates against the fp64 CPU twin on the
// same points, unbiasedness of the unbiased strategies on every integrand, random's convergence rate, and eq 3
// on the device's estimates. The validation layer is on; any message it emits fails the test.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <utility>

#include "gpu_fixture.h"
#include "integrate/convergence.h"
#include "integrate/gpu_integrate.h"
#include "integrate/integrands.h"
#include "integrate/predict.h"
#include "samplers/gpu_samplers.h"
#include "vk/context.h"

namespace stochspec {
namespace {

const IntegrandFamily kFamilies[] = {IntegrandFamily::occlusion, IntegrandFamily::constant, IntegrandFamily::linear,
                                     IntegrandFamily::zonePlate, IntegrandFamily::trig,     IntegrandFamily::gauss};

std::vector<Integrand> instances(IntegrandFamily family, std::uint32_t seed, int count) {
  std::vector<Integrand> out;
  for (int i = 0; i < count; ++i) out.push_back(makeIntegrand(family, seed, std::uint32_t(i)));
  return out;
}

// GpuTest's context, plus one integrator for the suite.
class IntegrateGpu : public GpuTest {
 protected:
  static void SetUpTestSuite() {
    GpuTest::SetUpTestSuite();
    if (!ctx_) return;
    try {
      integrator_ = new Integrator(*ctx_);
    } catch (const std::exception& e) {
      error_ = e.what();
      vk::destroyContext(*ctx_);
      delete ctx_;
      ctx_ = nullptr;
    }
  }
  static void TearDownTestSuite() {
    delete integrator_;
    integrator_ = nullptr;
    GpuTest::TearDownTestSuite();
  }
  static inline Integrator* integrator_ = nullptr;
};

// Per-realization estimates agree with the CPU twin on the very points the device generated. Tolerance: the
// sums differ only in order (tree vs sequential) and in the device's polynomial cos/sin/exp (≤ 1e-16 each).
TEST_F(IntegrateGpu, EstimatesEqualCpuTwin) {
  const int m = 6, count = 3;
  for (const char* key : {"random", "jitter", "gjitter:0.25", "sobol.owen", "poisson", "halton"}) {
    const SamplerRun run = makeRun(key, 100, 5);
    std::vector<std::vector<Integrand>> all;
    for (IntegrandFamily f : kFamilies) all.push_back(instances(f, 2, count));
    const auto gpu = integrator_->estimate(run, m, all);
    const PointSet points = samplePoints(*ctx_, run, m * count);
    for (std::size_t k = 0; k < all.size(); ++k) {
      const std::vector<double> cpu = estimateOnCpu(points, 0, m, all[k]);
      for (std::size_t r = 0; r < cpu.size(); ++r)
        EXPECT_NEAR(gpu[k][r], cpu[r], 1e-13) << key << " " << integrandName(all[k][0].family) << " r " << r;
    }
  }
}

// Large N in several batches: the estimates do not depend on how realizations are batched.
TEST_F(IntegrateGpu, LargeNMatchesCpuTwin) {
  const SamplerRun run = makeRun("jitter", 65536, 3);
  const auto gpu = integrator_->estimate(run, 2, {instances(IntegrandFamily::linear, 1, 1)});
  const PointSet points = samplePoints(*ctx_, run, 2);
  const std::vector<double> cpu = estimateOnCpu(points, 0, 2, instances(IntegrandFamily::linear, 1, 1));
  for (int r = 0; r < 2; ++r) EXPECT_NEAR(gpu[0][std::size_t(r)], cpu[std::size_t(r)], 1e-13);
}

// A range of realizations (a shard's) is bitwise that range of the whole run, across instances and batch starts,
// and its CPU twin numbers the realizations from the range's first.
TEST_F(IntegrateGpu, ARangeIsBitwiseThatPartOfTheWholeRun) {
  const int m = 5, count = 3;
  const SamplerRun run = makeRun("gjitter:0.25", 64, 7);
  std::vector<std::vector<Integrand>> all;
  for (IntegrandFamily f : kFamilies) all.push_back(instances(f, 4, count));
  const auto whole = integrator_->estimate(run, m, all);
  const PointSet points = samplePoints(*ctx_, run, m * count);
  for (const auto& [first, size] : std::vector<std::pair<int, int>>{{0, 15}, {3, 9}, {7, 1}, {14, 1}, {4, 0}}) {
    SCOPED_TRACE("[" + std::to_string(first) + ", +" + std::to_string(size) + ")");
    const auto part = integrator_->estimate(run, m, all, first, size);
    PointSet slice;
    slice.n = points.n;
    slice.realizations = size;
    slice.xy.assign(points.xy.begin() + 2 * first * points.n, points.xy.begin() + 2 * (first + size) * points.n);
    for (std::size_t k = 0; k < all.size(); ++k) {
      ASSERT_EQ(part[k].size(), std::size_t(size));
      EXPECT_EQ(std::memcmp(part[k].data(), whole[k].data() + first, std::size_t(size) * sizeof(double)), 0)
          << integrandName(all[k][0].family);
      const std::vector<double> cpu = estimateOnCpu(slice, first, m, all[k]);
      for (std::size_t r = 0; r < cpu.size(); ++r)
        EXPECT_NEAR(part[k][r], cpu[r], 1e-13) << integrandName(all[k][0].family) << " r " << first + int(r);
    }
  }
}

// Hard case 17: unbiased strategies have mean error within ±4 standard errors of 0.
TEST_F(IntegrateGpu, UnbiasedStrategiesOnEveryIntegrand) {
  const int m = 64, count = 8;
  std::vector<std::vector<Integrand>> all;
  for (IntegrandFamily f : kFamilies) all.push_back(instances(f, 21, count));
  for (const char* key : {"random", "jitter", "sobol.owen", "ujitter"}) {
    const auto est = integrator_->estimate(makeRun(key, 64, 8), m, all);
    for (std::size_t k = 0; k < all.size(); ++k) {
      std::vector<double> refs;
      for (const Integrand& f : all[k]) refs.push_back(f.reference);
      const EstimateSummary s = summarizeEstimates(est[k], m, refs);
      EXPECT_LE(std::abs(s.meanError), 4 * s.meanErrorSe)
          << key << " " << integrandName(all[k][0].family) << ": " << s.meanError << " ± " << s.meanErrorSe;
    }
  }
}

// Random sampling: relative variance ∝ N⁻¹, slope within 2 standard errors of −1 on test cases I–III.
TEST_F(IntegrateGpu, RandomVarianceSlopeIsMinusOne) {
  const int m = 100, count = 10;
  std::vector<std::vector<Integrand>> all;
  for (IntegrandFamily f : {IntegrandFamily::occlusion, IntegrandFamily::constant, IntegrandFamily::linear})
    all.push_back(instances(f, 4, count));
  std::vector<double> ns;
  std::vector<std::vector<double>> variance(all.size()), logSe(all.size());
  for (int n : {4, 9, 16, 36, 64, 121, 256, 529, 1024}) {
    ns.push_back(n);
    const auto est = integrator_->estimate(makeRun("random", n, 6), m, all);
    for (std::size_t k = 0; k < all.size(); ++k) {
      std::vector<double> refs;
      for (const Integrand& f : all[k]) refs.push_back(f.reference);
      const EstimateSummary s = summarizeEstimates(est[k], m, refs);
      variance[k].push_back(s.relVariance);
      logSe[k].push_back(s.relVarianceLogSe);
    }
  }
  for (std::size_t k = 0; k < all.size(); ++k) {
    const SlopeFit fit = fitLogLog(ns, variance[k], logSe[k]);
    EXPECT_NEAR(fit.slope, -1, 2 * fit.slopeSe) << integrandName(all[k][0].family) << " se " << fit.slopeSe;
  }
}

// Eq 3 on the device's estimates: error = Σ f̂(−ω)·S(ω) on the same points, to fp64 round-off.
TEST_F(IntegrateGpu, Eq3OnDeviceEstimates) {
  const std::vector<Integrand> f = instances(IntegrandFamily::trig, 13, 1);
  const auto terms = trigSpectrum(f[0]);
  for (const char* key : {"jitter", "gjitter:0.1", "grid"}) {
    const SamplerRun run = makeRun(key, 256, 2);
    const auto gpu = integrator_->estimate(run, 4, {f});
    const PointSet points = samplePoints(*ctx_, run, 4);
    for (int r = 0; r < 4; ++r)
      EXPECT_NEAR(gpu[0][std::size_t(r)] - f[0].reference, spectralError(terms, points, r).real(), 1e-13) << key;
  }
}

// What a prediction shard computes (docs/shards.md, --predict): the points of realizations [first, first + count)
// are those realizations of the whole run bit for bit, so their spectra at the integrand's frequencies are too, and
// the prediction from the concatenated spectra is the prediction from the points.
TEST_F(IntegrateGpu, PredictionInputsOfARangeAreThatRangeOfTheWholeRun) {
  const auto terms = trigSpectrum(instances(IntegrandFamily::trig, 5, 1)[0]);
  for (const char* key : {"jitter", "random", "poisson"}) {
    const SamplerRun run = makeRun(key, 64, 3);
    const PointSet whole = samplePoints(*ctx_, run, 6), part = samplePoints(*ctx_, run, 3, 2);
    ASSERT_EQ(part.realizations, 3);
    EXPECT_TRUE(std::equal(part.xy.begin(), part.xy.end(), whole.xy.begin() + 2 * 2 * 64)) << key;
    const auto all = spectraAtTerms(terms, whole), some = spectraAtTerms(terms, part);
    EXPECT_TRUE(std::equal(some.begin(), some.end(), all.begin() + std::ptrdiff_t(2 * terms.size()))) << key;
    const SpectralPrediction a = predictFromSpectra(terms, whole), b = predictFromSpectra(terms, all, 6);
    EXPECT_EQ(a.bias, b.bias);
    EXPECT_EQ(a.varianceExact, b.varianceExact);
    EXPECT_EQ(a.varianceEq5, b.varianceEq5);
  }
}

}  // namespace
}  // namespace stochspec
