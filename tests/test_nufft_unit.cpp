// The NUFFT's host numerics (docs/nufft.md): kernel parameters and fine grid from ε and σ as FINUFFT chooses
// them (plus the cells the hard cases need), where σ = 1.25 reaches ε, the piecewise polynomial against the kernel, φ̂
// by quadrature against a fine Riemann sum, the tolerance bounds, the cost model's choice, and the CPU twin (spreading,
// DFT of the fine grid, deconvolution) against the fp64 direct sum over every frequency. Label unit.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <complex>
#include <numbers>
#include <random>
#include <utility>
#include <vector>

#include "common/error.h"
#include "spectrum/nufft.h"
#include "spectrum/nufft_gpu.h"
#include "spectrum/reference.h"

namespace stochspec {
namespace {

TEST(NufftPlan, WidthShapeAndGridFromTolerance) {
  const NufftPlan p = makeNufftPlan(1e-6, 64, 100, false, Upsampling::two);
  EXPECT_EQ(p.width, 7);  // FINUFFT's 7 down to 1e-6, one more below (nufft.h)
  EXPECT_DOUBLE_EQ(p.beta, 2.30 * 7);
  EXPECT_EQ(p.fine, 128);
  EXPECT_EQ(makeNufftPlan(1e-12, 64, 100, true, Upsampling::two).width, 14);
  EXPECT_EQ(makeNufftPlan(1e-2, 64, 100, false, Upsampling::two).width, 3);
  EXPECT_EQ(makeNufftPlan(1e-6, 64, 100, true, Upsampling::two).width, 7);
  EXPECT_EQ(makeNufftPlan(9e-7, 64, 100, true, Upsampling::two).width, 9);
  EXPECT_EQ(p.scaleBits, 61 - 7);  // N = 100 < 2⁷
  EXPECT_EQ(makeNufftPlan(1e-6, 64, 1, false, Upsampling::two).scaleBits, 61);
  // σ = 1.25: FINUFFT's ⌈ln(1/ε)/(π√(1 − 1/σ))⌉ = 10 at 1e-6, plus 2; β = 0.97·π·(1 − 1/2.5)·w.
  const NufftPlan q = makeNufftPlan(1e-6, 64, 100, true, Upsampling::fiveFourths);
  EXPECT_EQ(q.upsampling, Upsampling::fiveFourths);
  EXPECT_EQ(q.width, 12);
  EXPECT_DOUBLE_EQ(q.beta, 0.97 * std::numbers::pi * 0.6 * 12);
  EXPECT_EQ(q.fine, 80);
  EXPECT_EQ(makeNufftPlan(1e-2, 64, 100, false, Upsampling::fiveFourths).width, 6);
  EXPECT_EQ(makeNufftPlan(1e-8, 64, 100, true, Upsampling::fiveFourths).width, 16);
  EXPECT_EQ(nufftWidth(1e-9, Upsampling::fiveFourths), 0) << "17 cells: over kNufftMaxWidth";
  EXPECT_EQ(makeNufftPlan(1e-6, 64, 100, false, Upsampling::two).upsampling, Upsampling::two);
}

bool sevenSmooth(int v) {
  for (int p : {2, 3, 5, 7})
    while (v % p == 0) v /= p;
  return v == 1;
}

// σ = 2: nf = 2K. σ = 1.25: the smallest even 7-smooth nf ≥ 1.25·K (VkFFT needs no Bluestein), at least 2w.
TEST(NufftPlan, FineGridPerUpsampling) {
  for (int k = 2; k <= 4096; k += 2) {
    EXPECT_EQ(nufftFineGrid(k, 8, Upsampling::two), std::max(2 * k, 16)) << k;
    const int nf = nufftFineGrid(k, 12, Upsampling::fiveFourths);
    EXPECT_TRUE(nf % 2 == 0 && sevenSmooth(nf) && 4 * nf >= 5 * k && nf >= 24) << k;
    for (int smaller = std::max((5 * k + 3) / 4, 24); smaller < nf; ++smaller)
      EXPECT_FALSE(smaller % 2 == 0 && sevenSmooth(smaller)) << k << " " << smaller;
  }
  EXPECT_EQ(nufftFineGrid(512, 12, Upsampling::fiveFourths), 640);
  EXPECT_EQ(nufftFineGrid(100, 12, Upsampling::fiveFourths), 126);
  EXPECT_EQ(nufftFineGrid(2048, 12, Upsampling::fiveFourths), 2560);
}

TEST(NufftPlan, WhereFiveFourthsReaches) {
  EXPECT_TRUE(upsamplingReaches(Upsampling::fiveFourths, 1e-4, false));
  EXPECT_FALSE(upsamplingReaches(Upsampling::fiveFourths, 9e-5, false)) << "fp32 stops at 1e-4";
  EXPECT_TRUE(upsamplingReaches(Upsampling::fiveFourths, 1e-8, true));
  EXPECT_FALSE(upsamplingReaches(Upsampling::fiveFourths, 1e-9, true)) << "w = 17";
  for (double eps : {0.1, 1e-6, 1e-12}) EXPECT_TRUE(upsamplingReaches(Upsampling::two, eps, eps < 1e-6));
  EXPECT_THROW(makeNufftPlan(1e-6, 64, 1, false, Upsampling::fiveFourths), Error);
  EXPECT_THROW(makeNufftPlan(1e-9, 64, 1, true, Upsampling::fiveFourths), Error);
  // auto never takes a σ that does not reach ε, whatever the model says.
  CostModel fftBound = builtinCostModel();
  fftBound.nufft32.fftNs = fftBound.nufft64.fftNs = 1e6;
  EXPECT_EQ(makeNufftPlan(1e-6, 64, 1, false, Upsampling::automatic, fftBound).upsampling, Upsampling::two);
  EXPECT_EQ(makeNufftPlan(1e-4, 64, 1, false, Upsampling::automatic, fftBound).upsampling, Upsampling::fiveFourths);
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
  EXPECT_THROW(parseUpsampling("1.5"), Error);
  EXPECT_THROW(parseUpsampling("2.0"), Error);
  EXPECT_EQ(parseUpsampling("1.25"), Upsampling::fiveFourths);
  EXPECT_EQ(parseUpsampling("auto"), Upsampling::automatic);
}

TEST(NufftPlan, PolynomialFollowsTheKernel) {
  for (const auto& [eps, sigma] : {std::pair{1e-2, Upsampling::two},
                                   {1e-6, Upsampling::two},
                                   {1e-12, Upsampling::two},
                                   {1e-2, Upsampling::fiveFourths},
                                   {1e-6, Upsampling::fiveFourths},
                                   {1e-8, Upsampling::fiveFourths}}) {
    const NufftPlan p = makeNufftPlan(eps, 64, 1, true, sigma);
    double worst = 0;
    for (int j = 0; j < p.width; ++j)
      for (int i = 0; i < 1000; ++i) {
        const double x = -1 + 2 * (i + 0.37) / 1000, s = (x + 1) / 2;
        double v = 0;
        for (int m = p.degree; m >= 0; --m) v = v * x + p.coef[std::size_t(j * (p.degree + 1) + m)];
        worst = std::max(worst, std::abs(v - esKernel((2 * j + 2 * s - p.width) / p.width, p.beta)));
      }
    EXPECT_LE(worst, eps / 10) << eps << " sigma " << upsamplingName(sigma);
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

// The binning's tiles: about 32 fine cells wide, at least 2 and at most 128 per side (nf = 8192 at K = 4096 would
// give 256: its 65 536 tiles, scanned by one invocation, went past lavapipe's 65 535 loop iterations, and the last
// tile's points overwrote the first slot).
TEST(NufftPlan, TilesPerSide) {
  for (const auto& [fine, bits] : std::vector<std::pair<int, int>>{
           {32, 1}, {64, 1}, {128, 2}, {640, 4}, {1024, 5}, {4096, 7}, {8192, 7}, {16384, 7}})
    EXPECT_EQ(nufftTileBits(fine), bits) << "nf = " << fine;
  EXPECT_EQ(nufftTile(0xffffffffu, 0xffffffffu, 7), (1u << 14) - 1);
  EXPECT_EQ(nufftTile(0x80000000u, 0x40000000u, 2), 4u * 1 + 2);
}

// The NUFFT's batches: the submissions `most` needs, as even as they go (VkFFT transforms the whole batch).
TEST(NufftBatch, SubmissionsAsEvenAsTheyGo) {
  EXPECT_EQ(NufftSpectrum::evenBatch(4, 3), 2u);  // 2 + 2, not 3 + 1
  EXPECT_EQ(NufftSpectrum::evenBatch(4, 4), 4u);
  EXPECT_EQ(NufftSpectrum::evenBatch(20, 4), 4u);
  EXPECT_EQ(NufftSpectrum::evenBatch(100, 64), 50u);
  EXPECT_EQ(NufftSpectrum::evenBatch(7, 3), 3u);  // 3 + 3 + 1: three submissions either way
  EXPECT_EQ(NufftSpectrum::evenBatch(1, 64), 1u);
}

TEST(NufftMethod, AutoPicksDirectForFewPointsAndNufftForMany) {
  EXPECT_EQ(chooseMethod(Method::automatic, 16, 512, 1e-6, "exact32", builtinCostModel()).method, Method::direct);
  EXPECT_EQ(chooseMethod(Method::automatic, 65536, 512, 1e-6, "exact32", builtinCostModel()).method, Method::nufft);
  EXPECT_EQ(chooseMethod(Method::direct, 65536, 512, 1e-6, "exact32", builtinCostModel()).method, Method::direct);
  EXPECT_NE(chooseMethod(Method::automatic, 16, 512, 1e-6, "exact32", builtinCostModel()).why.find("cost model"),
            std::string::npos);
}

// The CPU twin's largest |S − S_ref| over the K × K frequencies the direct reference holds.
double twinError(const NufftPlan& plan, const PointSet& set, int k) {
  const int half = k / 2, cols = k + 1;
  const auto ref = referenceSpectrum(set, 0, k);
  const std::vector<double> s = nufftSpectrumCpu(plan, set.xy.data(), set.n);
  double worst = 0;
  for (int row = 0; row <= half; ++row)
    for (int c = 0; c < k; ++c) {  // ωx = c − K/2 < K/2: the columns the K×K reference holds
      const std::complex<double> v(s[2 * std::size_t(row * cols + c)], s[2 * std::size_t(row * cols + c) + 1]);
      worst = std::max(worst, std::abs(v - ref[std::size_t(row) * k + c]));
    }
  return worst;
}

// The width at σ = 2 against the worst a point set can do: one point, |S| = 1 at every frequency, so the
// error at each is the kernel's own at that offset from the fine grid. Over 24 × 24 offsets within a cell (by
// symmetry, y ≤ x) the fp64 twin stays within 10ε at every decade that takes FINUFFT's width (largest 0.75 of
// it, at 1e-4) and at the finer ones that take a cell more (nufft.h).
TEST(NufftCpuTwin, OnePointAtEveryOffsetWithinTenEps) {
  const int k = 32;
  for (const double eps : {1e-1, 1e-2, 1e-3, 1e-4, 1e-5, 1e-6, 1e-7, 1e-9, 1e-12}) {
    const NufftPlan plan = makeNufftPlan(eps, k, 1, true, Upsampling::two);
    const double cell = 0x1p32 / plan.fine;
    double worst = 0;
    for (int ix = 0; ix < 24; ++ix)
      for (int iy = 0; iy <= ix; ++iy) {
        PointSet set;
        set.n = 1, set.realizations = 1;
        set.xy = {std::uint32_t((5 + ix / 24.0) * cell), std::uint32_t((9 + iy / 24.0) * cell)};
        worst = std::max(worst, twinError(plan, set, k));
      }
    EXPECT_LE(worst, 10 * eps) << "eps " << eps << ", w " << plan.width;
  }
}

// The CPU twin alone is a NUFFT at either σ: within 10ε of the direct sum over every frequency, also at the wrap.
TEST(NufftCpuTwin, MatchesDirectSum) {
  std::mt19937 rng(7);
  PointSet set;
  set.n = 50, set.realizations = 1;
  for (int i = 0; i < 2 * set.n; ++i) set.xy.push_back(std::uint32_t(rng()));
  set.xy[0] = 0xffffffffu;
  const int k = 32;
  for (const auto& [eps, sigma] : {std::pair{1e-3, Upsampling::two},
                                   {1e-6, Upsampling::two},
                                   {1e-10, Upsampling::two},
                                   {1e-3, Upsampling::fiveFourths},
                                   {1e-6, Upsampling::fiveFourths},
                                   {1e-8, Upsampling::fiveFourths}}) {
    const NufftPlan plan = makeNufftPlan(eps, k, set.n, true, sigma);
    EXPECT_EQ(plan.fine, sigma == Upsampling::two ? 64 : 40);
    EXPECT_LE(twinError(plan, set, k), 10 * eps) << eps << " sigma " << upsamplingName(sigma);
  }
}

}  // namespace
}  // namespace stochspec
