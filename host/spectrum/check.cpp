#include "spectrum/check.h"

#include <algorithm>
#include <cmath>

#include "common/rng.h"
#include "samplers/cpu_samplers.h"
#include "spectrum/reference.h"

namespace stochspec {
namespace {

double toroidalDistance(std::uint32_t a, std::uint32_t b) { return std::abs(double(std::int32_t(a - b))) * 0x1p-32; }

// Realization 0 of the device's points against the twin's: they agree bit for bit, every family on every device
// (the device's fp64 offsets use only exactly rounded operations, shaders/common/exact_math.glsl).
void checkPoints(const SamplerRun& run, const PointSet& twin, std::size_t twinFirst, const PointSet& device,
                 CheckResult& c) {
  const std::size_t words = 2 * std::size_t(run.n);
  for (std::size_t i = 0; i < words; ++i)
    c.pointsMaxDiff = std::max(c.pointsMaxDiff, toroidalDistance(twin.xy[twinFirst * words + i], device.xy[i]));
  if (c.pointsMaxDiff > 0) c.failures.push_back("points differ from the CPU twin");
  c.passed = c.failures.empty();
}

}  // namespace

void nufftCheckTolerances(double tolerance, int n, double& mean, double& moment) {
  const double delta = 10 * tolerance;
  mean = std::max(kMeanTolerance, delta);
  moment = std::max(kMomentTolerance, 2 * std::sqrt(double(n)) * delta + n * delta * delta);
}

CheckResult checkStatistics(const PointSet& all, std::uint32_t seed, int k, const SpectrumStats& stats,
                            double meanTolerance, double momentTolerance) {
  CheckResult c;
  c.meanTolerance = meanTolerance, c.momentTolerance = momentTolerance;
  const int half = k / 2, m = all.realizations, n = all.n;
  const int side = gridSide(n);
  // DC, the corners, an edge, the first harmonic and a grid's aliases, those of them that the K×K grid holds
  // (ω ∈ [−K/2, K/2 − 1]²; at K = 2 not even (1, 0)).
  std::vector<std::pair<int, int>> omegas;
  std::vector<std::pair<int, int>> fixed = {{0, 0}, {half - 1, half - 1}, {-half, -half}, {-half, 0}, {1, 0}};
  if (side > 0) fixed.insert(fixed.end(), {{side, 0}, {0, side}, {-side, side}});
  for (const auto& [wx, wy] : fixed)
    if (std::max(wx, wy) < half && std::min(wx, wy) >= -half) omegas.push_back({wx, wy});
  const double budget = 2e8 / (double(n) * m);  // direct-sum terms we are willing to spend
  const int wanted = int(std::clamp(budget, 16.0, 256.0));
  for (std::uint32_t i = 0; int(omegas.size()) < wanted; ++i) {
    const auto w = randomWords(seed, 0xfffffffeu, i, 7);
    omegas.push_back({int(w[0] % std::uint32_t(k)) - half, int(w[1] % std::uint32_t(k)) - half});
  }
  c.frequencies = int(omegas.size());
  double worst = -1;
  for (const auto& [wx, wy] : omegas) {
    Welford ref;
    for (int r = 0; r < m; ++r) {
      const auto s = directSpectrum(all, r, wx, wy);
      ref.add(s.real(), s.imag());
    }
    SpectrumStats one = finalize(1, n, {ref});
    const std::size_t i = stats.index(wx, wy);
    const double meanErr = std::hypot(stats.meanRe[i] - one.meanRe[0], stats.meanIm[i] - one.meanIm[0]);
    const double perErr = std::abs(stats.periodogram[i] - one.periodogram[0]) / std::max(1.0, one.periodogram[0]);
    // With M = 1 both variances are NaN (undefined), and there is nothing to compare.
    const double varErr = m < 2 ? 0.0 : std::abs(stats.variance[i] - one.variance[0]) / std::max(1.0, one.variance[0]);
    c.meanMaxError = std::max(c.meanMaxError, meanErr);
    c.periodogramMaxError = std::max(c.periodogramMaxError, perErr);
    c.varianceMaxError = std::max(c.varianceMaxError, varErr);
    const double score = std::max({meanErr / meanTolerance, perErr / momentTolerance, varErr / momentTolerance});
    if (score > worst) worst = score, c.worstFrequency = "(" + std::to_string(wx) + ", " + std::to_string(wy) + ")";
  }
  if (c.meanMaxError > meanTolerance) c.failures.push_back("mean spectrum differs from the fp64 reference");
  if (c.periodogramMaxError > momentTolerance) c.failures.push_back("periodogram differs from the fp64 reference");
  if (c.varianceMaxError > momentTolerance) c.failures.push_back("variance differs from the fp64 reference");
  c.passed = c.failures.empty();
  return c;
}

CheckResult checkAgainstCpu(const SamplerRun& run, const SpectrumOptions& options, const SpectrumResult& result) {
  const int m = options.realizations;
  if (double(run.n) * m > 5e7) {
    CheckResult c;
    c.skipped = "N·M > 5e7: the CPU twin would hold too many points; only the first realization's points are checked";
    checkPoints(run, generatePoints(run, std::uint32_t(options.first + result.pointsFirst), 1), 0, result.points, c);
    return c;
  }
  const PointSet twin = generatePoints(run, std::uint32_t(options.first), m);
  double meanTolerance = kMeanTolerance, momentTolerance = kMomentTolerance;
  if (result.method == Method::nufft) nufftCheckTolerances(options.tolerance, run.n, meanTolerance, momentTolerance);
  CheckResult c = checkStatistics(twin, run.seed, options.k, result.stats, meanTolerance, momentTolerance);
  checkPoints(run, twin, std::size_t(result.pointsFirst), result.points, c);
  return c;
}

CheckResult checkAgainstPoints(const PointSet& all, const SpectrumOptions& options, const SpectrumResult& result) {
  double meanTolerance = kMeanTolerance, momentTolerance = kMomentTolerance;
  if (result.method == Method::nufft) nufftCheckTolerances(options.tolerance, all.n, meanTolerance, momentTolerance);
  if (options.first == 0 && options.realizations == all.realizations)
    return checkStatistics(all, 1, options.k, result.stats, meanTolerance, momentTolerance);
  PointSet part;  // a shard's or part's realizations only
  part.n = all.n;
  part.realizations = options.realizations;
  const std::size_t words = 2 * std::size_t(all.n);
  part.xy.assign(all.xy.begin() + std::ptrdiff_t(words * std::size_t(options.first)),
                 all.xy.begin() + std::ptrdiff_t(words * std::size_t(options.first + options.realizations)));
  return checkStatistics(part, 1, options.k, result.stats, meanTolerance, momentTolerance);
}

nlohmann::json checkResultJson(const CheckResult& check) {
  return {{"passed", check.passed},
          {"points_max_diff", check.pointsMaxDiff},
          {"frequencies", check.frequencies},
          {"mean_max_abs_error", check.meanMaxError},
          {"periodogram_max_rel_error", check.periodogramMaxError},
          {"variance_max_rel_error", check.varianceMaxError},
          {"mean_tolerance", check.meanTolerance},
          {"moment_tolerance", check.momentTolerance},
          {"worst_frequency", check.worstFrequency},
          {"failures", check.failures},
          {"skipped", check.skipped}};
}

}  // namespace stochspec
