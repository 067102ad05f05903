// The in-run check's own rules (host/spectrum/check.cpp): each precision mode's tolerances, a check that could
// not compare the statistics reports `skipped`, and a host sampler's points are checked for what defines them.
#include <gtest/gtest.h>

#include "samplers/cpu_samplers.h"
#include "samplers/poisson.h"
#include "spectrum/check.h"

namespace stochspec {
namespace {

TEST(CheckTolerances, EachModeGetsTheErrorItsArithmeticCanMake) {
  const int n = 1024, k = 512;
  const CheckTolerances naive = checkTolerances(Precision::naive32, Method::direct, 0, n, k);
  const CheckTolerances fp32 = checkTolerances(Precision::exact32acc64, Method::direct, 0, n, k);
  const CheckTolerances fp64 = checkTolerances(Precision::fp64, Method::direct, 0, n, k);
  EXPECT_EQ(checkTolerances(Precision::exact32, Method::direct, 0, n, k).mean, kMeanTolerance);
  EXPECT_EQ(fp32.mean, kMeanTolerance);
  // naive32 rounds the phase 2π(ω·x) in fp32: δ grows with K (7.7e-4 at K 512), past what its hard cases reach
  // (1.7e-4 at x = 1 − 2⁻²⁴, docs/numerics.md).
  EXPECT_NEAR(naive.mean, 7.7e-4, 1e-5);
  EXPECT_LT(checkTolerances(Precision::naive32, Method::direct, 0, n, 64).mean, naive.mean / 7);
  // fp64 is held to 1e-12, six orders tighter than the fp32 spectra, its moments to at least 1e-10.
  EXPECT_EQ(fp64.mean, 1e-12);
  EXPECT_LT(fp64.moment, 1e-9);
  EXPECT_GE(fp64.moment, 1e-10);
  // The moments follow from δ: 2√N·δ + Nδ², at least the floor.
  EXPECT_DOUBLE_EQ(naive.moment, 2 * 32 * naive.mean + n * naive.mean * naive.mean);
  EXPECT_DOUBLE_EQ(fp32.moment, 2 * 32 * kMeanTolerance + n * kMeanTolerance * kMeanTolerance);
  EXPECT_EQ(checkTolerances(Precision::exact32acc64, Method::direct, 0, 256, k).moment, kMomentTolerance);
  // The NUFFT's 10ε, where it is the larger.
  EXPECT_EQ(checkTolerances(Precision::fp64, Method::nufft, 1e-9, n, k).mean, 1e-8);
  EXPECT_EQ(checkTolerances(Precision::fp64, Method::nufft, 1e-14, n, k).mean, 1e-12);
}

// A run too large to twin on the CPU (N·M > 5e7) compares realization 0's points only: status `skipped`.
TEST(CheckStatus, AStatisticsComparisonNotMadeIsSkippedNotPassed) {
  const SamplerRun run{parseSamplerKey("jitter"), 65536, 1};
  SpectrumOptions options;
  options.realizations = 1000;
  SpectrumResult result;
  result.points = generatePoints(run, 0, 1);
  const CheckResult check = checkAgainstCpu(run, options, result);
  EXPECT_TRUE(check.passed);
  EXPECT_STREQ(check.status(), "skipped");
  EXPECT_EQ(check.points, "twin");
  EXPECT_EQ(checkResultJson(check)["status"], "skipped");
  result.points.xy[5] ^= 1u;
  EXPECT_STREQ(checkAgainstCpu(run, options, result).status(), "failed");
}

// Poisson disk's points are the host's, so they are held to their minimum distance, not compared with themselves.
TEST(CheckStatus, PoissonPointsAreHeldToTheirMinimumDistance) {
  const SamplerRun run{parseSamplerKey("poisson"), 500, 3};
  SpectrumOptions options;
  options.realizations = 200000;  // over 5e7 points: only the points are checked
  SpectrumResult result;
  result.points = generatePoints(run, 0, 1);
  CheckResult check = checkAgainstCpu(run, options, result);
  EXPECT_TRUE(check.passed) << check.points;
  EXPECT_EQ(check.points.rfind("poisson: minimum toroidal distance", 0), 0u) << check.points;
  // Point 1 moved onto point 0 (a pair at distance 0, wherever they were).
  result.points.xy[2] = result.points.xy[0], result.points.xy[3] = result.points.xy[1] + 1u;
  check = checkAgainstCpu(run, options, result);
  EXPECT_FALSE(check.passed);
  EXPECT_STREQ(check.status(), "failed");
}

}  // namespace
}  // namespace stochspec
