// The NUFFT's host numerics (docs/nufft.md): kernel parameters from ε as FINUFFT chooses them, the piecewise
// polynomial against the kernel, φ̂ by quadrature against a fine Riemann sum, the tolerance bounds, the cost
// model's choice, and the CPU twin (spreading, DFT of the fine grid, deconvolution) against the fp64 direct sum
// over every frequency. Label unit.
#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <numbers>
#include <random>

#include "common/error.h"
#include "spectrum/nufft.h"
#include "spectrum/reference.h"

namespace stochspec {
namespace {

TEST(NufftPlan, WidthShapeAndGridFromTolerance) {
  const NufftPlan p = makeNufftPlan(1e-6, 64, 100, false);
  EXPECT_EQ(p.width, 8);  // FINUFFT's 7, plus one (nufft.h)
  EXPECT_DOUBLE_EQ(p.beta, 2.30 * 8);
  EXPECT_EQ(p.fine, 128);
  EXPECT_EQ(makeNufftPlan(1e-12, 64, 100, true).width, 14);
  EXPECT_EQ(makeNufftPlan(1e-2, 64, 100, false).width, 4);
  EXPECT_EQ(p.scaleBits, 61 - 7);  // N = 100 < 2⁷
  EXPECT_EQ(makeNufftPlan(1e-6, 64, 1, false).scaleBits, 61);
}

TEST(NufftPlan, ToleranceBounds) {
  EXPECT_THROW(makeNufftPlan(1e-7, 64, 1, false), Error);  // fp32 stops at 1e-6
  EXPECT_NO_THROW(makeNufftPlan(1e-7, 64, 1, true));
  EXPECT_THROW(makeNufftPlan(1e-13, 64, 1, true), Error);
  EXPECT_THROW(makeNufftPlan(0.5, 64, 1, true), Error);
  EXPECT_THROW(makeNufftPlan(std::nan(""), 64, 1, true), Error);
  EXPECT_THROW(makeNufftPlan(1e-3, 63, 1, true), Error);
  EXPECT_THROW(parseMethod("fast"), Error);
  EXPECT_EQ(parseMethod("auto"), Method::automatic);
}

TEST(NufftPlan, PolynomialFollowsTheKernel) {
  for (double eps : {1e-2, 1e-6, 1e-12}) {
    const NufftPlan p = makeNufftPlan(eps, 64, 1, true);
    double worst = 0;
    for (int j = 0; j < p.width; ++j)
      for (int i = 0; i < 1000; ++i) {
        const double x = -1 + 2 * (i + 0.37) / 1000, s = (x + 1) / 2;
        double v = 0;
        for (int m = p.degree; m >= 0; --m) v = v * x + p.coef[std::size_t(j * (p.degree + 1) + m)];
        worst = std::max(worst, std::abs(v - esKernel((2 * j + 2 * s - p.width) / p.width, p.beta)));
      }
    EXPECT_LE(worst, eps / 10) << eps;
  }
}

TEST(NufftPlan, KernelFourierTransformByQuadrature) {
  const int w = 7, nf = 128;
  const double beta = 2.3 * w;
  for (double omega : {0.0, 17.0, 32.0}) {
    double sum = 0;
    const int steps = 200000;
    for (int i = 0; i < steps; ++i) {
      const double s = -w / 2.0 + w * (i + 0.5) / steps;
      sum += esKernel(2 * s / w, beta) * std::cos(2 * std::numbers::pi * omega * s / nf) * w / steps;
    }
    EXPECT_NEAR(esKernelFourier(omega, w, beta, nf), sum, 1e-9 * sum) << omega;
  }
}

TEST(NufftMethod, AutoPicksDirectForFewPointsAndNufftForMany) {
  EXPECT_EQ(chooseMethod(Method::automatic, 16, 512, 1e-6, "exact32", builtinCostModel()).method, Method::direct);
  EXPECT_EQ(chooseMethod(Method::automatic, 65536, 512, 1e-6, "exact32", builtinCostModel()).method, Method::nufft);
  EXPECT_EQ(chooseMethod(Method::direct, 65536, 512, 1e-6, "exact32", builtinCostModel()).method, Method::direct);
  EXPECT_NE(chooseMethod(Method::automatic, 16, 512, 1e-6, "exact32", builtinCostModel()).why.find("cost model"),
            std::string::npos);
}

// The CPU twin alone is a NUFFT: within 10ε of the direct sum over every frequency, also at the wrap.
TEST(NufftCpuTwin, MatchesDirectSum) {
  std::mt19937 rng(7);
  PointSet set;
  set.n = 50, set.realizations = 1;
  for (int i = 0; i < 2 * set.n; ++i) set.xy.push_back(std::uint32_t(rng()));
  set.xy[0] = 0xffffffffu;
  const int k = 32, half = k / 2, cols = k + 1;
  const auto ref = referenceSpectrum(set, 0, k);
  for (double eps : {1e-3, 1e-6, 1e-10}) {
    const NufftPlan plan = makeNufftPlan(eps, k, set.n, true);
    const std::vector<double> s = nufftSpectrumCpu(plan, set.xy.data(), set.n);
    double worst = 0;
    for (int row = 0; row <= half; ++row)
      for (int c = 0; c < k; ++c) {  // ωx = c − K/2 < K/2: the columns the K×K reference holds
        const std::complex<double> v(s[2 * std::size_t(row * cols + c)], s[2 * std::size_t(row * cols + c) + 1]);
        worst = std::max(worst, std::abs(v - ref[std::size_t(row) * k + c]));
      }
    EXPECT_LE(worst, 10 * eps) << eps;
  }
}

}  // namespace
}  // namespace stochspec
