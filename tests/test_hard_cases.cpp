// The numerical hard cases (docs/numerics.md, "Hard cases"), for the accurate precision modes exact32-acc64 and fp64
// (label `hard`); the bench reports which cases naive32 and exact32 (fp32 accumulation) fail, and by how much.
// Tolerances are the cases' own unless a comment says why a mode gets another. Case 16 (bad point files) is in
// test_points_file.cpp and test_cli_points.cpp, case 17 (integration) in test_integrate*.cpp.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <complex>
#include <fstream>
#include <numbers>
#include <random>

#include "common/rng.h"
#include "gpu_fixture.h"
#include "io/points_file.h"
#include "samplers/cpu_samplers.h"
#include "spectrum/gpu_spectrum.h"
#include "spectrum/reference.h"

namespace stochspec {
namespace {

constexpr double kPi = std::numbers::pi;

class HardCase : public GpuTest, public ::testing::WithParamInterface<Precision> {
 protected:
  SpectrumOptions options(int k, int m) const {
    SpectrumOptions o;
    o.k = k;
    o.realizations = m;
    o.precision = GetParam();
    return o;
  }
  SpectrumStats ofPoints(const PointSet& set, int k) const {
    return computeSpectrumOfPoints(*ctx_, set, options(k, set.realizations)).stats;
  }
  SpectrumResult ofSampler(const std::string& key, int n, int m, int k, std::uint32_t seed = 5) const {
    SpectrumOptions o = options(k, m);
    o.keepAllPoints = true;
    return computeSpectrum(*ctx_, makeRun(key, n, seed), o);
  }
  bool fp64() const { return GetParam() == Precision::fp64; }

  // Two UTK texts read with --wrap must give bitwise the same spectrum.
  void expectSameSpectrumUnderWrap(const std::string& a, const std::string& b) const {
    const auto dir = std::filesystem::temp_directory_path() / ("stochspec-hard-wrap-" + std::to_string(::getpid()));
    std::filesystem::create_directories(dir);
    std::ofstream(dir / "a.txt") << a;
    std::ofstream(dir / "b.txt") << b;
    const SpectrumStats sa = ofPoints(readPoints(dir / "a.txt", PointFormat::utkText, WrapPolicy::wrap), 64);
    const SpectrumStats sb = ofPoints(readPoints(dir / "b.txt", PointFormat::utkText, WrapPolicy::wrap), 64);
    EXPECT_EQ(sa.meanRe, sb.meanRe);
    EXPECT_EQ(sa.meanIm, sb.meanIm);
    std::filesystem::remove_all(dir);
  }
};

PointSet pointsOf(int m, std::vector<std::uint32_t> xy) {
  PointSet p;
  p.realizations = m;
  p.n = int(xy.size() / 2 / m);
  p.xy = std::move(xy);
  return p;
}

double meanError(const SpectrumStats& s, int wx, int wy, std::complex<double> expected) {
  const std::size_t i = s.index(wx, wy);
  return std::hypot(s.meanRe[i] - expected.real(), s.meanIm[i] - expected.imag());
}

template <class F>
void forEachOmega(int k, F f) {
  for (int wy = -k / 2; wy < k / 2; ++wy)
    for (int wx = -k / 2; wx < k / 2; ++wx) f(wx, wy);
}

// 1: any set at ω = 0: S = 1, V = 0.
TEST_P(HardCase, C01_DcIsOneWithZeroVariance) {
  const SpectrumStats s = ofSampler("random", 256, 4, 64).stats;
  EXPECT_LE(meanError(s, 0, 0, 1.0), 1e-6);
  EXPECT_GE(s.variance[s.index(0, 0)], 0.0);
  EXPECT_LE(s.variance[s.index(0, 0)], 1e-12);
}

// 2: one point at (0, 0) gives S ≡ 1; at (½, ½), S = (−1)^(ωx+ωy) — all 262 144 frequencies.
TEST_P(HardCase, C02_OnePointAtTheOriginAndAtTheCentre) {
  const SpectrumStats origin = ofPoints(pointsOf(1, {0u, 0u}), 512);
  const SpectrumStats centre = ofPoints(pointsOf(1, {0x80000000u, 0x80000000u}), 512);
  double worstOrigin = 0, worstCentre = 0;
  forEachOmega(512, [&](int wx, int wy) {
    worstOrigin = std::max(worstOrigin, meanError(origin, wx, wy, 1.0));
    worstCentre = std::max(worstCentre, meanError(centre, wx, wy, (wx + wy) % 2 ? -1.0 : 1.0));
  });
  EXPECT_LE(worstOrigin, 1e-6);
  EXPECT_LE(worstCentre, 1e-6);
}

// 3: x = 1 − 2⁻²⁴ matches the fp64 reference; x = 1.0 wraps to x = 0 under --wrap (rejected otherwise: the
// reader tests cover that), so its spectrum is the origin's bit for bit.
TEST_P(HardCase, C03_CoordinatesNextToOne) {
  const std::uint32_t u = 0xffffff00u;  // (1 − 2⁻²⁴)·2³²
  const SpectrumStats s = ofPoints(pointsOf(1, {u, u}), 512);
  double worst = 0;
  forEachOmega(512, [&](int wx, int wy) {
    worst = std::max(worst, meanError(s, wx, wy, referencePhasor(wx, u) * referencePhasor(wy, u)));
  });
  EXPECT_LE(worst, 1e-6);

  expectSameSpectrumUnderWrap("1.0 1.0\n", "0 0\n");
}

// 4: 64×64 centred grid: |S| = 1 at the aliases (sign (−1)^(a+b)), ≈ 0 elsewhere, V ≡ 0 and never negative.
// 7: gjitter:0 is the same computation, bit for bit, with no NaN.
TEST_P(HardCase, C04_C07_GridAliasesAndZeroSigma) {
  const SpectrumStats grid = ofSampler("grid", 4096, 2, 512).stats;
  const SpectrumStats sigma0 = ofSampler("gjitter:0", 4096, 2, 512).stats;
  double worst = 0, maxVar = 0, minVar = 0;
  forEachOmega(512, [&](int wx, int wy) {
    const bool alias = wx % 64 == 0 && wy % 64 == 0;
    const double expected = alias ? ((wx / 64 + wy / 64) % 2 ? -1.0 : 1.0) : 0.0;
    worst = std::max(worst, meanError(grid, wx, wy, expected));
    maxVar = std::max(maxVar, grid.variance[grid.index(wx, wy)]);
    minVar = std::min(minVar, grid.variance[grid.index(wx, wy)]);
  });
  EXPECT_LE(worst, 2e-6);
  EXPECT_LE(maxVar, 1e-12);
  EXPECT_GE(minVar, 0.0);
  EXPECT_EQ(grid.meanRe, sigma0.meanRe);
  EXPECT_EQ(grid.meanIm, sigma0.meanIm);
  EXPECT_EQ(grid.variance, sigma0.variance);
  for (double v : sigma0.periodogram) ASSERT_TRUE(std::isfinite(v));
}

// 5: a grid with one random toroidal shift per realization (ujitter): |S|² = 1 at every alias in every
// realization, and ⟨S⟩ → 0 off DC: at an alias ⟨S⟩ is the mean of M unit phasors with uniform phase, so
// M·|⟨S⟩|² is about exponential(1); 6σ-like bound: M·|⟨S⟩|² < 30 (p ≈ 1e-13 per alias).
TEST_P(HardCase, C05_UniformJitterAliases) {
  const int m = 64, k = 128;
  const SpectrumStats s = ofSampler("ujitter", 256, m, k).stats;
  for (int a = -4; a < 4; ++a)
    for (int b = -4; b < 4; ++b) {
      const std::size_t i = s.index(16 * a, 16 * b);
      EXPECT_NEAR(s.periodogram[i] / 256, 1.0, 1e-6) << "alias " << a << "," << b;
      if (a || b) {
        EXPECT_LT(m * s.amplitude[i] * s.amplitude[i], 30.0) << "alias " << a << "," << b;
      }
    }
}

// 6: Gaussian jitter down to σ = 1e-6: ⟨S⟩ = grid·exp(−2π²σ²|ω|²) and N·V = −expm1(−4π²σ²|ω|²), σ the actual
// standard deviation (fraction/k). The variance estimate of one ω over M realizations has relative standard error
// about √(2/(M − 1)); averaged over the aliases-free ring 48 ≤ |ω| < 64 of F frequencies the bound is taken for
// one frequency (6·√(2/(M−1))), conservative because nearby ω are correlated. fp32 modes compute S with ≈1e-7
// relative error, which swamps V at σ = 1e-6 (N·V ≈ 1e-9): there only fp64 is held to the bound.
TEST_P(HardCase, C06_GaussianJitterDownToOneMillionth) {
  const int k = 16, n = k * k, m = 400, K = 128;
  for (double fraction : {1e-2, 1e-4, 1e-6}) {
    if (fraction < 1e-5 && !fp64()) continue;
    const SpectrumStats s = ofSampler("gjitter:" + std::to_string(fraction), n, m, K).stats;
    const double sigma = fraction / k;
    double ratioSum = 0;
    int count = 0;
    forEachOmega(K, [&](int wx, int wy) {
      const double r = std::hypot(wx, wy);
      if (r < 48 || r >= 64) return;
      const double exact = -std::expm1(-4 * kPi * kPi * sigma * sigma * (wx * wx + wy * wy));
      ratioSum += s.variance[s.index(wx, wy)] / exact;
      ++count;
    });
    EXPECT_NEAR(ratioSum / count, 1.0, 6 * std::sqrt(2.0 / (m - 1))) << "σ = " << fraction;
    // ⟨S⟩ at the first alias: grid sign times φ(ω) (the mean over M has standard error √(V/M)).
    const double phi = std::exp(-2 * kPi * kPi * sigma * sigma * 16 * 16);
    const double se = std::sqrt(-std::expm1(-4 * kPi * kPi * sigma * sigma * 256) / n / m);
    EXPECT_NEAR(s.meanRe[s.index(16, 0)], -phi, 6 * se + 2e-6) << "σ = " << fraction;
  }
}

// 8: white noise: periodogram and N·V ≈ 1 off DC. The case asks for N = 4096, M = 10⁴ on 512²; here N = 4096 with
// M = 1000 on a 16² grid (CI time). Per ω the periodogram is a mean of M exponential(1) values: ±6/√M; the mean
// over the H = 127 independent half-plane frequencies: ±6/√(M·H).
TEST_P(HardCase, C08_WhiteNoise) {
  const int m = 1000, k = 16;
  const SpectrumStats s = ofSampler("random", 4096, m, k).stats;
  double sum = 0;
  int count = 0;
  forEachOmega(k, [&](int wx, int wy) {
    if (wx == -k / 2 || wy == -k / 2 || (wy < 0) || (wy == 0 && wx <= 0)) return;  // one of each ±ω pair
    const std::size_t i = s.index(wx, wy);
    EXPECT_NEAR(s.periodogram[i], 1.0, 6 / std::sqrt(m));
    EXPECT_NEAR(s.variance[i], 1.0, 6 / std::sqrt(m));
    sum += s.periodogram[i];
    ++count;
  });
  EXPECT_NEAR(sum / count, 1.0, 6 / std::sqrt(double(m) * count));
}

// 9: Hermitian symmetry over the whole grid. The device gets ±ωx from one pair of sums (P ± iQ) for ωy ≤ 0 and
// the host mirrors the rest, so it holds by construction: a wrong sign or a misplaced mirror would break it.
TEST_P(HardCase, C09_HermitianSymmetry) {
  const int k = 512;
  const SpectrumStats s = ofSampler("random", 256, 1, k).stats;
  double worst = 0;
  for (int wy = -k / 2 + 1; wy < k / 2; ++wy)
    for (int wx = -k / 2 + 1; wx < k / 2; ++wx)
      worst = std::max(worst, std::hypot(s.meanRe[s.index(wx, wy)] - s.meanRe[s.index(-wx, -wy)],
                                         s.meanIm[s.index(wx, wy)] + s.meanIm[s.index(-wx, -wy)]));
  EXPECT_LE(worst, 2e-7);
}

// 10: N = 65 536 random points against the fp64 direct sum at the aliases of a 256×256 grid and 1000 random ω.
TEST_P(HardCase, C10_SixtyFiveThousandPoints) {
  const SpectrumResult r = ofSampler("random", 65536, 1, 512, 9);
  std::vector<std::pair<int, int>> omegas;
  for (int a = -1; a <= 0; ++a)
    for (int b = -1; b <= 0; ++b) omegas.push_back({256 * a, 256 * b});
  for (std::uint32_t i = 0; i < 1000; ++i) {
    const auto w = randomWords(77, 0, i, 0);
    omegas.push_back({int(w[0] % 512) - 256, int(w[1] % 512) - 256});
  }
  double worst = 0;
  for (const auto& [wx, wy] : omegas)
    worst = std::max(worst, meanError(r.stats, wx, wy, directSpectrum(r.points, 0, wx, wy)));
  EXPECT_LE(worst, 3e-6);
}

// 11: 65 536 copies of one point: |S| = 1 with that point's phase.
TEST_P(HardCase, C11_ManyCopiesOfOnePoint) {
  const std::uint32_t ux = 0x12345678u, uy = 0xdeadbeefu;
  std::vector<std::uint32_t> xy;
  for (int j = 0; j < 65536; ++j) xy.insert(xy.end(), {ux, uy});
  const SpectrumStats s = ofPoints(pointsOf(1, xy), 128);
  double worst = 0;
  forEachOmega(128, [&](int wx, int wy) {
    worst = std::max(worst, meanError(s, wx, wy, referencePhasor(wx, ux) * referencePhasor(wy, uy)));
  });
  EXPECT_LE(worst, 1e-6);
}

// 12: M = 10⁵ realizations: the device's sequential Welford equals an fp64 batched Chan merge of the reference
// spectra. fp64 to rel 1e-12; the fp32-spectrum modes to their S error (2e-6 absolute on the mean, 1e-4 rel).
TEST_P(HardCase, C12_HundredThousandRealizations) {
  const int m = 100000, k = 4, n = 4;
  const SpectrumResult r = ofSampler("random", n, m, k, 3);
  // Chan's merge of per-batch (count, mean, m2), batches of 1000, per ω.
  for (int wy = -k / 2; wy < k / 2; ++wy)
    for (int wx = -k / 2; wx < k / 2; ++wx) {
      double count = 0, meanRe = 0, meanIm = 0, m2 = 0;
      for (int b0 = 0; b0 < m; b0 += 1000) {
        Welford w;
        for (int rr = b0; rr < b0 + 1000; ++rr) {
          const auto s = directSpectrum(r.points, rr, wx, wy);
          w.add(s.real(), s.imag());
        }
        const double total = count + w.count, dRe = w.meanRe - meanRe, dIm = w.meanIm - meanIm;
        m2 += w.m2Re + w.m2Im + (dRe * dRe + dIm * dIm) * count * w.count / total;
        meanRe += dRe * w.count / total, meanIm += dIm * w.count / total, count = total;
      }
      const std::size_t i = r.stats.index(wx, wy);
      const double variance = n * m2 / (count - 1);
      if (fp64()) {
        EXPECT_NEAR(r.stats.meanRe[i], meanRe, 1e-12 * std::max(1.0, std::abs(meanRe)));
        EXPECT_NEAR(r.stats.variance[i], variance, 1e-12 * std::max(1.0, variance));
      } else {
        EXPECT_NEAR(r.stats.meanRe[i], meanRe, 2e-6);
        EXPECT_NEAR(r.stats.variance[i], variance, 1e-4 * std::max(1.0, variance));
      }
    }
}

// 13: shifting coordinates by whole turns, or jittering past 0 into negative values, leaves the fixed-point
// coordinates, and so S, unchanged: bitwise.
TEST_P(HardCase, C13_IntegerShiftsAndNegativeCoordinatesWrap) {
  expectSameSpectrumUnderWrap("0.25 0.75\n0.5 0.125\n", "3.25 -0.25\n-1.5 2.125\n");
}

// 14: every point duplicated: S unchanged — 1e-12 in fp64; the fp32 modes sum 2N terms in another order, so
// their S moves by their rounding (2e-7).
TEST_P(HardCase, C14_DuplicatedPoints) {
  const PointSet once = generatePoints(makeRun("random", 256, 4), 0, 1);
  PointSet twice = once;
  twice.n = 512;
  twice.xy.insert(twice.xy.end(), once.xy.begin(), once.xy.end());
  const SpectrumStats a = ofPoints(once, 128), b = ofPoints(twice, 128);
  double worst = 0;
  for (std::size_t i = 0; i < a.meanRe.size(); ++i)
    worst = std::max(worst, std::hypot(a.meanRe[i] - b.meanRe[i], a.meanIm[i] - b.meanIm[i]));
  EXPECT_LE(worst, fp64() ? 1e-12 : 2e-7);
}

// 15: shuffled points give the same spectrum within 2e-6; a rerun with the same seed is bitwise identical.
TEST_P(HardCase, C15_ShuffleAndRerun) {
  PointSet set = generatePoints(makeRun("jitter", 256, 8), 0, 1);
  const SpectrumStats a = ofPoints(set, 128), again = ofPoints(set, 128);
  std::vector<std::pair<std::uint32_t, std::uint32_t>> pts;
  for (int j = 0; j < set.n; ++j) pts.push_back({set.x(0, j), set.y(0, j)});
  std::shuffle(pts.begin(), pts.end(), std::mt19937(42));
  for (int j = 0; j < set.n; ++j) set.xy[2 * j] = pts[j].first, set.xy[2 * j + 1] = pts[j].second;
  const SpectrumStats shuffled = ofPoints(set, 128);
  double worst = 0;
  for (std::size_t i = 0; i < a.meanRe.size(); ++i)
    worst = std::max(worst, std::hypot(a.meanRe[i] - shuffled.meanRe[i], a.meanIm[i] - shuffled.meanIm[i]));
  EXPECT_LE(worst, 2e-6);
  EXPECT_EQ(a.meanRe, again.meanRe);
  EXPECT_EQ(a.variance, again.variance);
}

INSTANTIATE_TEST_SUITE_P(Modes, HardCase, ::testing::Values(Precision::exact32acc64, Precision::fp64),
                         [](const auto& param) {
                           std::string name = precisionName(param.param);
                           std::replace(name.begin(), name.end(), '-', '_');
                           return name;
                         });

}  // namespace
}  // namespace stochspec
