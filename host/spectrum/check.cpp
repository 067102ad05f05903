#include "spectrum/check.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "common/error.h"
#include "common/rng.h"
#include "samplers/cpu_samplers.h"
#include "samplers/poisson.h"
#include "spectrum/reference.h"

namespace stochspec {
namespace {

double toroidalDistance(std::uint32_t a, std::uint32_t b) { return std::abs(double(std::int32_t(a - b))) * 0x1p-32; }

// A host sampler's points are the twin's by construction (the device only receives them): checked instead for
// what defines them. Poisson disk: no two of realization 0's points closer than the radius on the torus, in O(N)
// with a grid of cells at least r wide (so a pair closer than r is in neighbouring cells).
void checkHostPoints(const SamplerRun& run, const PointSet& device, CheckResult& c) {
  switch (run.spec.family) {
    case Family::poisson:
      break;
    case Family::poissonMaximal:  // its radius is its own (returned by the sampler), not the key's
      c.points = "host sampler: not compared (the device receives the host's points)";
      return;
    case Family::random:
    case Family::grid:
    case Family::ujitter:
    case Family::jitter:
    case Family::gjitter:
    case Family::bjitter:
    case Family::ugjitter:
    case Family::rotgrid:
    case Family::sobol:
    case Family::sobolSkip:
    case Family::sobolShift:
    case Family::sobolLinear:
    case Family::sobolOwen:
    case Family::halton:
    case Family::hammersley:
    case Family::lhs:
      throw Error(Exit::internal, "checkHostPoints: '" + run.spec.key + "' is made on the device");
  }
  const double r = poissonMinDistance(run.n, run.spec.poissonRadius);
  const int cells = std::max(1, int(1 / r));
  std::vector<std::vector<int>> grid(std::size_t(cells) * cells);
  const auto coordinate = [&](int i, int axis) { return device.xy[2 * std::size_t(i) + axis] * 0x1p-32; };
  const auto cellOf = [&](double x) { return std::min(cells - 1, int(x * cells)); };
  for (int i = 0; i < run.n; ++i)
    grid[std::size_t(cellOf(coordinate(i, 1))) * cells + cellOf(coordinate(i, 0))].push_back(i);
  double closest = 1;
  for (int i = 0; i < run.n; ++i) {
    const int cx = cellOf(coordinate(i, 0)), cy = cellOf(coordinate(i, 1));
    for (int dy = -1; dy <= 1; ++dy)
      for (int dx = -1; dx <= 1; ++dx)
        for (int j : grid[std::size_t((cy + dy + cells) % cells) * cells + (cx + dx + cells) % cells]) {
          if (j <= i) continue;
          const double ex = toroidalDistance(device.xy[2 * std::size_t(i)], device.xy[2 * std::size_t(j)]);
          const double ey = toroidalDistance(device.xy[2 * std::size_t(i) + 1], device.xy[2 * std::size_t(j) + 1]);
          closest = std::min(closest, std::hypot(ex, ey));
        }
  }
  c.points = "poisson: minimum toroidal distance " + std::to_string(closest) + " >= radius " + std::to_string(r);
  if (closest < r) c.failures.push_back("Poisson disk points closer than the radius");
  c.passed = c.failures.empty();
}

// Realization 0 of the device's points against the twin's: they agree bit for bit, every family on every device
// (the device's fp64 offsets use only exactly rounded operations, shaders/common/exact_math.glsl).
void checkPoints(const SamplerRun& run, const PointSet& twin, std::size_t twinFirst, const PointSet& device,
                 CheckResult& c) {
  if (!run.spec.onGpu()) {
    checkHostPoints(run, device, c);
    return;
  }
  c.points = "twin";
  const std::size_t words = 2 * std::size_t(run.n);
  for (std::size_t i = 0; i < words; ++i)
    c.pointsMaxDiff = std::max(c.pointsMaxDiff, toroidalDistance(twin.xy[twinFirst * words + i], device.xy[i]));
  if (c.pointsMaxDiff > 0) c.failures.push_back("points differ from the CPU twin");
  c.passed = c.failures.empty();
}

}  // namespace

const char* CheckResult::status() const {
  if (!failures.empty()) return "failed";
  return skipped.empty() ? "passed" : "skipped";
}

CheckTolerances checkTolerances(Precision precision, Method method, double nufftTolerance, int n, int k) {
  double delta = kMeanTolerance, floor = kMomentTolerance;
  switch (precision) {
    case Precision::naive32:
      delta = 2 * std::numbers::pi * k * 0x1p-22;
      break;
    case Precision::exact32:
    case Precision::exact32acc64:
      break;
    case Precision::fp64:
      delta = 1e-12, floor = 1e-10;
      break;
  }
  if (method == Method::nufft) delta = std::max(delta, 10 * nufftTolerance);
  return {delta, std::max(floor, 2 * std::sqrt(double(n)) * delta + n * delta * delta)};
}

CheckResult checkStatistics(const PointSet& all, std::uint32_t seed, int k, const SpectrumStats& stats,
                            CheckTolerances tolerances) {
  CheckResult c;
  const double meanTolerance = tolerances.mean, momentTolerance = tolerances.moment;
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
  CheckResult c =
      checkStatistics(twin, run.seed, options.k, result.stats,
                      checkTolerances(options.precision, result.method, options.tolerance, run.n, options.k));
  checkPoints(run, twin, std::size_t(result.pointsFirst), result.points, c);
  return c;
}

CheckResult checkAgainstPoints(const PointSet& all, const SpectrumOptions& options, const SpectrumResult& result) {
  const CheckTolerances tolerances =
      checkTolerances(options.precision, result.method, options.tolerance, all.n, options.k);
  CheckResult c;
  if (options.first == 0 && options.realizations == all.realizations) {
    c = checkStatistics(all, 1, options.k, result.stats, tolerances);
  } else {
    PointSet part;  // a shard's or part's realizations only
    part.n = all.n;
    part.realizations = options.realizations;
    const std::size_t words = 2 * std::size_t(all.n);
    part.xy.assign(all.xy.begin() + std::ptrdiff_t(words * std::size_t(options.first)),
                   all.xy.begin() + std::ptrdiff_t(words * std::size_t(options.first + options.realizations)));
    c = checkStatistics(part, 1, options.k, result.stats, tolerances);
  }
  c.points = "input points: the device received them";
  return c;
}

nlohmann::json checkResultJson(const CheckResult& check) {
  return {{"status", check.status()},
          {"passed", check.passed},
          {"points", check.points},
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
