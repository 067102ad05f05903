// The NUFFT path (docs/nufft.md) against the fp64 direct sum over every frequency of the grid: max |S − S_ref|
// ≤ 10ε for fp32 (ε ≥ 1e-6) and fp64 (ε ≥ 1e-12) at upsampling σ = 2, and at σ = 1.25 where it reaches ε, on random and
// jittered points and the hard cases (a point at 1 − 2⁻³², every point on one spot, points on fine-grid nodes, a
// regular grid's aliases; the outermost frequencies ±K/2 are part of every comparison), also at N = 65 536 and
// K = 2048; its statistics against the direct path's; reruns and batching bit for bit. Labels gpu and hard.
#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <complex>
#include <cstring>
#include <random>

#include "gpu_fixture.h"
#include "samplers/cpu_samplers.h"
#include "spectrum/check.h"
#include "spectrum/gpu_spectrum.h"
#include "spectrum/nufft.h"
#include "spectrum/nufft_gpu.h"
#include "spectrum/reference.h"
#include "vk/buffer.h"

namespace stochspec {
namespace {

struct Mode {
  Precision precision;
  double tolerance;
  Upsampling upsampling;
  bool batchingAndRerun;  // also check batching and a rerun bit for bit (the tightest ε of each precision and σ)
  // exact32-acc64 with the NUFFT's arithmetic by the cost model (chooseNufftArithmetic: fp64 where cheaper, and
  // the only one at σ = 1.25 below 1e-4); else an exact32-acc64 mode's NUFFT runs in fp32.
  bool mixed = false;
};

void PrintTo(const Mode& m, std::ostream* os) {  // instead of gtest's bytes (with the struct's padding)
  *os << precisionName(m.precision) << " eps " << m.tolerance << " sigma " << upsamplingName(m.upsampling);
}

std::string modeName(const ::testing::TestParamInfo<Mode>& info) {
  const int digits = int(std::lround(-std::log10(info.param.tolerance)));
  const char* arithmetic = info.param.precision == Precision::fp64 ? "fp64" : info.param.mixed ? "acc64mixed" : "fp32";
  return std::string(arithmetic) + "_eps1e" + std::to_string(digits) +
         (info.param.upsampling == Upsampling::two ? "_sigma2" : "_sigma1p25");
}

PointSet randomPoints(int n, std::uint32_t seed) {
  std::mt19937 rng(seed);
  PointSet p;
  p.n = n, p.realizations = 1;
  for (int i = 0; i < 2 * n; ++i) p.xy.push_back(std::uint32_t(rng()));
  return p;
}

PointSet pointsOf(std::vector<std::uint32_t> xy) {
  PointSet p;
  p.n = int(xy.size() / 2), p.realizations = 1, p.xy = std::move(xy);
  return p;
}

class Nufft : public GpuTest, public ::testing::WithParamInterface<Mode> {
 protected:
  SpectrumOptions options(int k, int m) const {
    SpectrumOptions o;
    o.k = k, o.realizations = m, o.precision = GetParam().precision;
    o.method = Method::nufft, o.tolerance = GetParam().tolerance, o.upsampling = GetParam().upsampling;
    o.nufftFp32 = !GetParam().mixed;
    return o;
  }
  // max |S − S_ref| over the whole K×K grid of realization 0 (M = 1: the mean is S).
  double maxError(const PointSet& set, int k) const {
    const SpectrumResult r = computeSpectrumOfPoints(*ctx_, set, options(k, 1));
    EXPECT_EQ(r.method, Method::nufft);
    EXPECT_EQ(r.nufft.upsampling, GetParam().upsampling);
    EXPECT_EQ(r.nufft.fp64, GetParam().precision == Precision::fp64 || GetParam().mixed);
    const std::vector<std::complex<double>> ref = referenceSpectrum(set, 0, k);
    double worst = 0;
    const int half = k / 2;
    for (int y = 0; y < k; ++y)
      for (int x = 0; x < k; ++x) {
        const std::size_t i = r.stats.index(x - half, y - half);
        const std::complex<double> s(r.stats.meanRe[i], r.stats.meanIm[i]);
        worst = std::max(worst, std::abs(s - ref[std::size_t(y) * k + x]));
      }
    return worst;
  }
  double bound() const { return 10 * GetParam().tolerance; }
};

TEST_P(Nufft, RandomAndJitteredPointsEveryFrequency) {
  for (const auto& [n, k] : {std::pair{1, 64}, {16, 128}, {1000, 128}})
    EXPECT_LE(maxError(randomPoints(n, std::uint32_t(n + k)), k), bound()) << n << " " << k;
  EXPECT_LE(maxError(generatePoints(makeRun("jitter", 1024, 3), 0, 1), 128), bound()) << "jitter";
}

TEST_P(Nufft, HardCases) {
  // The wrap: x = 1 − 2⁻³² (the largest coordinate) and y = 0, next to a point at the origin.
  EXPECT_LE(maxError(pointsOf({0xffffffffu, 0u, 0u, 0xffffffffu, 0u, 0u}), 64), bound()) << "wrap";
  // Every point on one spot: |S| = 1 everywhere, the largest grid values.
  EXPECT_LE(maxError(pointsOf(std::vector<std::uint32_t>(2000, 0x9e3779b9u)), 64), bound()) << "one spot";
  // Points exactly on fine-grid nodes, s = 0 in the kernel: multiples of 2³²/nf where that is an integer (nf = 128
  // at σ = 2), else of 2³² over nf's largest power-of-two factor (nf = 80 at σ = 1.25: every fifth node).
  const Upsampling sigma = GetParam().upsampling;
  const int fine = nufftFineGrid(64, nufftWidth(GetParam().tolerance, sigma), sigma);
  const std::uint32_t node = 1u << (32 - std::countr_zero(unsigned(fine)));
  std::vector<std::uint32_t> nodes;
  for (std::uint32_t i = 0; i < 40; ++i) nodes.insert(nodes.end(), {i * 3u * node, (i * 7u + 5u) * node});
  EXPECT_LE(maxError(pointsOf(nodes), 64), bound()) << "fine-grid nodes";
  // A regular 16×16 grid: |S| = 1 at its aliases (±16, ±32 on K = 64), 0 between.
  EXPECT_LE(maxError(generatePoints(makeRun("grid", 256, 1), 0, 1), 64), bound()) << "grid aliases";
}

TEST_P(Nufft, StatisticsMatchDirectRerunsBitwise) {
  const SamplerRun run = makeRun("jitter", 256, 9);
  const int k = 64, m = 6;
  static const SpectrumStats ref = [&] {  // the fp64 direct path, once for every mode
    SpectrumOptions direct = options(k, m);
    direct.method = Method::direct, direct.precision = Precision::fp64;
    return computeSpectrum(*ctx_, run, direct).stats;
  }();
  const SpectrumResult a = computeSpectrum(*ctx_, run, options(k, m));
  const CheckTolerances tolerances =
      checkTolerances(GetParam().precision, Method::nufft, GetParam().tolerance, run.n, k);
  const double meanTol = tolerances.mean, momentTol = tolerances.moment;
  for (std::size_t i = 0; i < ref.meanRe.size(); ++i) {
    ASSERT_LE(std::hypot(a.stats.meanRe[i] - ref.meanRe[i], a.stats.meanIm[i] - ref.meanIm[i]), meanTol) << i;
    ASSERT_LE(std::abs(a.stats.periodogram[i] - ref.periodogram[i]) / std::max(1.0, ref.periodogram[i]), momentTol);
    ASSERT_LE(std::abs(a.stats.variance[i] - ref.variance[i]) / std::max(1.0, ref.variance[i]), momentTol);
    ASSERT_GE(a.stats.variance[i], 0.0) << i;
  }
  // The in-run check passes with the NUFFT's tolerances.
  EXPECT_TRUE(checkAgainstCpu(run, options(k, m), a).passed);
  // Batching (one realization per submission) and a rerun change nothing, bit for bit (the tightest fp32 and
  // fp64 modes of each σ; each batch size is a VkFFT plan of its own, seconds to compile on lavapipe).
  if (!GetParam().batchingAndRerun) return;
  SpectrumOptions one = options(k, m);
  one.batch = 1;
  EXPECT_EQ(a.state.values, computeSpectrum(*ctx_, run, one).state.values);
  EXPECT_EQ(a.state.values, computeSpectrum(*ctx_, run, options(k, m)).state.values);
}

INSTANTIATE_TEST_SUITE_P(Modes, Nufft,
                         // σ = 2: fp32 at 1e-2, 1e-4 (the closest to 10ε of the decades from 1e-1 to 1e-6 with
                         // w = ⌈log10(1/ε)⌉ + 1: 0.72 of it on the hard cases) and 1e-6; fp64 below, where w takes
                         // a cell more. Each mode costs CI about 10 s.
                         // σ = 1.25 reaches fp32 down to 1e-4 and fp64 down to 1e-8 (w = 16; nufft.h).
                         ::testing::Values(Mode{Precision::exact32acc64, 1e-2, Upsampling::two, false},
                                           Mode{Precision::exact32acc64, 1e-4, Upsampling::two, false},
                                           Mode{Precision::exact32acc64, 1e-6, Upsampling::two, true},
                                           Mode{Precision::fp64, 1e-9, Upsampling::two, false},
                                           Mode{Precision::fp64, 1e-12, Upsampling::two, true},
                                           Mode{Precision::exact32acc64, 1e-2, Upsampling::fiveFourths, false},
                                           Mode{Precision::exact32acc64, 1e-4, Upsampling::fiveFourths, true},
                                           Mode{Precision::fp64, 1e-8, Upsampling::fiveFourths, true},
                                           Mode{Precision::exact32acc64, 1e-6, Upsampling::fiveFourths, true, true}),
                         modeName);

// The device's fixed-point fine grids are the CPU twin's bit for bit (nufft_spread.comp, spreadCpu), fp32 and
// fp64 kernels at σ = 2 and 1.25, on every llvmpipe code path (the SSE4.1 rerun runs this test too): random points,
// the wrap at 1 − 2⁻³², fine-grid nodes and 100 copies of one point, three realizations in one batch.
TEST_F(GpuTest, NufftSpreadingIsTheCpuTwinsBitForBit) {
  std::vector<std::uint32_t> xy = randomPoints(300, 11).xy;
  xy.insert(xy.end(), {0xffffffffu, 0u, 0u, 0xffffffffu, 1u << 25, 3u << 25});
  for (int i = 0; i < 100; ++i) xy.insert(xy.end(), {0x9e3779b9u, 0x7f4a7c15u});
  const int n = int(xy.size() / 2), realizations = 3;
  for (std::size_t r = 1; r < realizations; ++r)  // the others: the first's points moved by a fraction of a cell
    for (int i = 0; i < 2 * n; ++i) xy.push_back(xy[std::size_t(i)] + std::uint32_t(r) * 0x01234567u);
  vk::Buffer points = vk::createBuffer(*ctx_, xy.size() * sizeof(std::uint32_t), vk::Memory::host);
  std::memcpy(points.mapped, xy.data(), xy.size() * sizeof(std::uint32_t));
  const struct {
    bool fp64;
    double tolerance;
    Upsampling sigma;
  } plans[] = {{false, 1e-6, Upsampling::two},
               {true, 1e-12, Upsampling::two},
               {false, 1e-4, Upsampling::fiveFourths},
               {true, 1e-8, Upsampling::fiveFourths}};
  for (const auto& [fp64, tolerance, sigma] : plans) {
    const NufftPlan plan = makeNufftPlan(tolerance, 64, n, fp64, sigma);
    NufftSpectrum nufft(*ctx_, plan, NufftLayout{plan.fine, 1}, n, realizations, fp64);
    const std::vector<std::int64_t> device = nufft.spreadGrids(points, realizations);
    const std::size_t cells = std::size_t(plan.fine) * plan.fine;
    for (std::size_t r = 0; r < realizations; ++r) {
      const std::vector<std::int64_t> twin = spreadCpu(plan, xy.data() + r * 2 * std::size_t(n), n);
      EXPECT_TRUE(std::equal(twin.begin(), twin.end(), device.begin() + std::ptrdiff_t(r * cells)))
          << (fp64 ? "fp64" : "fp32") << " kernel, sigma " << upsamplingName(sigma) << ", realization " << r;
    }
  }
  vk::destroyBuffer(*ctx_, points);
}

// The spreading's order: each realization's own points, every one once, by non-decreasing tile (nufftTile); the
// hard corners (0 and 1 − 2⁻³²) and a spot that holds many points included.
TEST_F(GpuTest, NufftBinningSortsEachRealizationByTile) {
  std::vector<std::uint32_t> xy = randomPoints(700, 5).xy;
  xy.insert(xy.end(), {0xffffffffu, 0xffffffffu, 0u, 0u, 0xffffffffu, 0u});
  for (int i = 0; i < 50; ++i) xy.insert(xy.end(), {0x9e3779b9u, 0x7f4a7c15u});
  const int n = int(xy.size() / 2), realizations = 2;
  for (int i = 0; i < 2 * n; ++i) xy.push_back(xy[std::size_t(i)] ^ 0x80000000u);  // the other: moved by ½
  vk::Buffer points = vk::createBuffer(*ctx_, xy.size() * sizeof(std::uint32_t), vk::Memory::host);
  std::memcpy(points.mapped, xy.data(), xy.size() * sizeof(std::uint32_t));
  for (const int k : {64, 512}) {
    const NufftPlan plan = makeNufftPlan(1e-6, k, n, false, Upsampling::two);
    const int bits = nufftTileBits(plan.fine);
    EXPECT_EQ(1 << bits, k == 64 ? 4 : 32) << "tiles about 32 cells wide, at least 2 per side";
    NufftSpectrum nufft(*ctx_, plan, NufftLayout{plan.fine, 1}, n, realizations, false);
    const std::vector<std::uint32_t> sorted = nufft.sortPoints(points, realizations);
    for (std::size_t r = 0; r < realizations; ++r) {
      std::vector<std::pair<std::uint32_t, std::uint64_t>> in, out;  // (tile, point)
      for (std::size_t i = r * n; i < (r + 1) * n; ++i) {
        const auto point = [](const std::vector<std::uint32_t>& v, std::size_t j) {
          return std::uint64_t(v[2 * j]) << 32 | v[2 * j + 1];
        };
        in.emplace_back(nufftTile(xy[2 * i], xy[2 * i + 1], bits), point(xy, i));
        out.emplace_back(nufftTile(sorted[2 * i], sorted[2 * i + 1], bits), point(sorted, i));
      }
      EXPECT_TRUE(
          std::is_sorted(out.begin(), out.end(), [](const auto& a, const auto& b) { return a.first < b.first; }))
          << "K " << k << ", realization " << r;
      std::sort(in.begin(), in.end());
      std::sort(out.begin(), out.end());
      EXPECT_EQ(in, out) << "K " << k << ", realization " << r << ": not a permutation of its points";
    }
  }
  vk::destroyBuffer(*ctx_, points);
}

// The largest grid, K = 4096: the fine grid (8192²) spread, converted and transformed in bands, the binning at its
// most tiles, and a point in the last tile (x = y = 1 − 2⁻³²), which a scan cut short by lavapipe's loop cap once
// dropped. S against the direct sum at the grid's corners, the axes' ends and random frequencies, within 10ε.
TEST_F(GpuTest, NufftAtTheLargestGrid) {
  PointSet set = randomPoints(2000, 9);
  set.xy.insert(set.xy.end(), {0xffffffffu, 0xffffffffu, 0u, 0u, 0xffffffffu, 0x7fffffffu});
  set.n = int(set.xy.size() / 2);
  const int k = 4096, half = k / 2;
  SpectrumOptions o;
  o.k = k, o.realizations = 1, o.precision = Precision::exact32, o.method = Method::nufft, o.tolerance = 1e-6;
  const SpectrumResult r = computeSpectrumOfPoints(*ctx_, set, o);
  EXPECT_LT(r.nufftLayout.bandRows, r.nufft.fine) << "the fine grid in bands";
  std::vector<std::pair<int, int>> omegas = {
      {-half, -half}, {half - 1, -half}, {-half, half - 1}, {half - 1, half - 1}, {0, -half}, {-half, 0}, {0, 0},
      {1, -1}};
  std::mt19937 rng(3);
  for (int i = 0; i < 40; ++i) omegas.emplace_back(int(rng() % k) - half, int(rng() % k) - half);
  for (const auto& omega : omegas) {
    const std::complex<double> want = directSpectrum(set, 0, omega.first, omega.second);
    const std::size_t j = r.stats.index(omega.first, omega.second);
    EXPECT_LE(std::abs(std::complex<double>(r.stats.meanRe[j], r.stats.meanIm[j]) - want), 10 * o.tolerance)
        << "omega (" << omega.first << ", " << omega.second << ")";
  }
}

// The largest sizes over every frequency of the grid, as the parametrized tests above do at K ≤ 128:
// N = 65 536 random and jittered points on K = 512, and on K = 2048 (a 4096² fine grid at σ = 2) 1000 random
// points and 1000 on one spot (|S| = 1 everywhere, the largest error at the outermost frequencies), at the tightest
// tolerance of each arithmetic at σ = 2 (fp32 1e-6, fp64 1e-12) and of fp64 at σ = 1.25 (1e-8), against the fp64
// direct sum on the device (the CPU's would take minutes here; the direct path is held to the CPU's elsewhere).
TEST_F(GpuTest, NufftEveryFrequencyAtTheLargeSizes) {
  const struct {
    const char* name;
    PointSet set;
    int k;
  } cases[] = {{"random", randomPoints(65536, 21), 512},
               {"jitter", generatePoints(makeRun("jitter", 65536, 22), 0, 1), 512},
               {"random", randomPoints(1000, 23), 2048},
               {"one spot", pointsOf(std::vector<std::uint32_t>(2000, 0x9e3779b9u)), 2048}};
  for (const auto& [name, set, k] : cases) {
    SpectrumOptions o;
    o.k = k, o.realizations = 1, o.method = Method::direct, o.precision = Precision::fp64;
    const SpectrumStats ref = computeSpectrumOfPoints(*ctx_, set, o).stats;
    const struct {
      Precision precision;
      double tolerance;
      Upsampling sigma;
    } modes[] = {{Precision::exact32, 1e-6, Upsampling::two},
                 {Precision::fp64, 1e-12, Upsampling::two},
                 {Precision::fp64, 1e-8, Upsampling::fiveFourths}};
    for (const auto& [precision, tolerance, sigma] : modes) {
      o.method = Method::nufft, o.precision = precision, o.tolerance = tolerance, o.upsampling = sigma;
      const SpectrumResult r = computeSpectrumOfPoints(*ctx_, set, o);
      ASSERT_EQ(r.method, Method::nufft);
      double worst = 0;
      for (std::size_t i = 0; i < ref.meanRe.size(); ++i)
        worst = std::max(worst, std::hypot(r.stats.meanRe[i] - ref.meanRe[i], r.stats.meanIm[i] - ref.meanIm[i]));
      std::printf("%s, N = %d, K = %d, %s, eps %g (sigma %s, w %d, nf %d): max |S - S_ref| = %.2g, %.3f of 10 eps\n",
                  name, set.n, k, precisionName(precision), tolerance, upsamplingName(r.nufft.upsampling),
                  r.nufft.width, r.nufft.fine, worst, worst / (10 * tolerance));
      EXPECT_LE(worst, 10 * tolerance) << name << ", N " << set.n << ", K " << k << ", " << precisionName(precision);
    }
  }
}

// fp32 statistics (exact32) through the NUFFT: the same spectra, rounded to fp32 for the Welford state.
TEST_F(GpuTest, NufftExact32Statistics) {
  const PointSet set = randomPoints(500, 4);
  SpectrumOptions o;
  o.k = 64, o.precision = Precision::exact32, o.method = Method::nufft, o.tolerance = 1e-5;
  const SpectrumStats s = computeSpectrumOfPoints(*ctx_, set, o).stats;
  const auto ref = referenceSpectrum(set, 0, 64);
  double worst = 0;
  for (int y = 0; y < 64; ++y)
    for (int x = 0; x < 64; ++x) {
      const std::size_t i = s.index(x - 32, y - 32);
      worst = std::max(worst, std::abs(std::complex<double>(s.meanRe[i], s.meanIm[i]) - ref[std::size_t(y) * 64 + x]));
    }
  EXPECT_LE(worst, 1e-4);
}

}  // namespace
}  // namespace stochspec
