// The host side of the spatial measures: options, the exact pcf bin edges, the CPU twin of the pair pass and the
// fp64 finalization shared by both paths.
#include "measures/measures.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <numbers>

#include "common/error.h"
#include "common/welford.h"

namespace stochspec {
namespace {

constexpr double kUnit = 0x1p-32;
constexpr const char* kMeasureNames[] = {"pcf", "discrepancy", "mindist"};
constexpr unsigned kMeasureList[] = {kPcfMeasure, kDiscrepancyMeasure, kMinDistanceMeasure};

// Neumaier's compensated sum, operation for operation as NEUMAIER in shaders/measures/pairs.comp.
struct Compensated {
  double s = 0, c = 0;
  void add(double v) {
    const double t = s + v;
    const double e = std::abs(s) >= std::abs(v) ? (s - t) + v : (v - t) + s;
    c += e;
    s = t;
  }
  double value() const { return s + c; }
};

std::uint32_t axisDistance(std::uint32_t a, std::uint32_t b) {
  const std::uint32_t d = a - b;
  return d > 0x80000000u ? 0u - d : d;
}

// The five kernels K(x_i, x_j) of one pair, as pairs.comp computes them.
void pairKernels(double xi, double yi, double xj, double yj, double out[gpu::kDiscrepancyKinds]) {
  const double a[2] = {xi, yi}, b[2] = {xj, yj};
  double star[2], centered[2], wrap[2], symmetric[2], general[2];
  for (int k = 0; k < 2; ++k) {
    const double hi = std::abs(a[k] - 0.5), hj = std::abs(b[k] - 0.5), d = std::abs(a[k] - b[k]);
    const double m = std::max(a[k], b[k]);
    star[k] = 1.0 - m;
    centered[k] = ((1.0 + 0.5 * hi) + 0.5 * hj) - 0.5 * d;
    wrap[k] = 1.5 - d * (1.0 - d);
    symmetric[k] = 1.0 - d;
    general[k] = 2.0 - m;
  }
  out[0] = star[0] * star[1];
  out[1] = centered[0] * centered[1];
  out[2] = wrap[0] * wrap[1];
  out[3] = symmetric[0] * symmetric[1];
  out[4] = general[0] * general[1];
}

Spread spreadOf(const std::vector<double>& values) {
  Spread s;
  if (values.empty()) return s;
  s.min = *std::min_element(values.begin(), values.end());
  s.max = *std::max_element(values.begin(), values.end());
  double mean = 0, m2 = 0;  // in realization order
  for (std::size_t i = 0; i < values.size(); ++i) welfordAdd(mean, m2, values[i], double(i + 1));
  s.mean = mean;
  s.sd = values.size() > 1 ? std::sqrt(m2 / double(values.size() - 1)) : 0;
  return s;
}

}  // namespace

unsigned parseMeasures(const std::string& list) {
  unsigned bits = 0;
  std::size_t start = 0;
  while (start <= list.size()) {
    const std::size_t comma = std::min(list.find(',', start), list.size());
    const std::string name = list.substr(start, comma - start);
    unsigned bit = 0;
    for (int i = 0; i < 3; ++i)
      if (name == kMeasureNames[i]) bit = kMeasureList[i];
    if (bit == 0) throw Error(Exit::usage, "unknown measure '" + name + "' (known: pcf, discrepancy, mindist)");
    if (bits & bit) throw Error(Exit::usage, "measure '" + name + "' is named twice");
    bits |= bit;
    start = comma + 1;
  }
  return bits;
}

std::string measuresName(unsigned measures) {
  std::string s;
  for (int i = 0; i < 3; ++i)
    if (measures & kMeasureList[i]) s += (s.empty() ? "" : ",") + std::string(kMeasureNames[i]);
  return s;
}

const char* discrepancyName(DiscrepancyKind kind) {
  switch (kind) {
    case DiscrepancyKind::l2star:
      return "l2star";
    case DiscrepancyKind::centered:
      return "centered";
    case DiscrepancyKind::wraparound:
      return "wraparound";
    case DiscrepancyKind::symmetric:
      return "symmetric";
    default:
      return "generalized";
  }
}

DiscrepancyKind parseDiscrepancyKind(const std::string& name) {
  for (DiscrepancyKind k : kDiscrepancyKinds)
    if (name == discrepancyName(k)) return k;
  throw Error(Exit::usage,
              "unknown discrepancy '" + name + "' (known: l2star, centered, wraparound, symmetric, generalized)");
}

double randomDiscrepancySquared(DiscrepancyKind kind, int n) {
  // Per kind: (∫ K(x, x) dx − ∫∫ K) in two dimensions.
  switch (kind) {
    case DiscrepancyKind::l2star:
      return (1.0 / 4 - 1.0 / 9) / n;
    case DiscrepancyKind::centered:
      return (25.0 / 16 - 169.0 / 144) / n;
    case DiscrepancyKind::wraparound:
      return (9.0 / 4 - 16.0 / 9) / n;
    case DiscrepancyKind::symmetric:
      return (4.0 - 16.0 / 9) / n;
    default:
      return (9.0 / 4 - 16.0 / 9) / n;
  }
}

void validateMeasureOptions(const MeasureOptions& options, int n) {
  if (options.measures == 0 || (options.measures & ~unsigned(kAllMeasures)))
    throw Error(Exit::usage, "--measures: name at least one of pcf, discrepancy, mindist");
  if (options.bins < 1 || options.bins > int(gpu::kMeasureMaxBins))
    throw Error(Exit::usage, "--bins: " + std::to_string(options.bins) + " is outside [1, " +
                                 std::to_string(gpu::kMeasureMaxBins) + "]");
  if (n < 1) throw Error(Exit::usage, "the measures need at least one point");
  if (n < 2 && (options.measures & (kPcfMeasure | kMinDistanceMeasure)))
    throw Error(Exit::usage, "--measures: pcf and mindist need N >= 2 (a pair of points); N = 1 has only discrepancy");
  if (options.blockRows < 0 || options.cols < 0 || options.cols % int(gpu::kMeasureTile) != 0 ||
      options.submissionPairs < 0)
    throw Error(Exit::internal, "measures: blockRows ≥ 0, cols a multiple of kMeasureTile, submissionPairs ≥ 0");
}

std::vector<std::uint64_t> pcfEdges(int bins) {
  std::vector<std::uint64_t> edges(std::size_t(bins) + 1);
  __extension__ using u128 = unsigned __int128;  // b²·2⁶² needs 82 bits
  const u128 b2 = u128(unsigned(bins)) * unsigned(bins);
  for (int b = 0; b <= bins; ++b) {
    const u128 num = (u128(unsigned(b)) * unsigned(b)) << 62;
    edges[std::size_t(b)] = std::uint64_t((num + b2 - 1) / b2);
  }
  return edges;
}

PairSums pairSumsCpu(const PointSet& points, int r, const MeasureOptions& options) {
  const int n = points.n;
  const bool pcf = options.measures & kPcfMeasure, disc = options.measures & kDiscrepancyMeasure,
             mind = options.measures & kMinDistanceMeasure;
  PairSums out;
  const std::vector<std::uint64_t> edges = pcf ? pcfEdges(options.bins) : std::vector<std::uint64_t>{};
  if (pcf) out.pairs.assign(std::size_t(options.bins), 0);
  Compensated total[gpu::kDiscrepancyKinds];
  for (int i = 0; i < n; ++i) {
    const std::uint32_t uxi = points.x(r, i), uyi = points.y(r, i);
    const double xi = double(uxi) * kUnit, yi = double(uyi) * kUnit;
    Compensated row[gpu::kDiscrepancyKinds];
    for (int j = i + 1; j < n; ++j) {
      const std::uint32_t uxj = points.x(r, j), uyj = points.y(r, j);
      if (pcf || mind) {
        const std::uint64_t dx = axisDistance(uxi, uxj), dy = axisDistance(uyi, uyj);
        const std::uint64_t d2 = dx * dx + dy * dy;
        if (mind) out.minDistance2 = std::min(out.minDistance2, d2);
        if (pcf && d2 < edges.back()) {
          // The bin by binary search: the device guesses and corrects, both land on the same exact bin.
          const auto it = std::upper_bound(edges.begin(), edges.end(), d2);
          ++out.pairs[std::size_t(it - edges.begin() - 1)];
        }
      }
      if (disc) {
        double k[gpu::kDiscrepancyKinds];
        pairKernels(xi, yi, double(uxj) * kUnit, double(uyj) * kUnit, k);
        for (unsigned q = 0; q < gpu::kDiscrepancyKinds; ++q) row[q].add(k[q]);
      }
    }
    if (disc)
      for (unsigned q = 0; q < gpu::kDiscrepancyKinds; ++q) total[q].add(row[q].value());
  }
  if (disc)
    for (unsigned q = 0; q < gpu::kDiscrepancyKinds; ++q) out.upper[q] = total[q].value();
  return out;
}

double hexagonalDistance(int n) { return std::sqrt(2.0 / (std::sqrt(3.0) * n)); }

MeasuresResult finalizeMeasures(const PointSet& points, std::vector<PairSums> sums, const MeasureOptions& options) {
  MeasuresResult res;
  res.n = points.n;
  res.realizations = int(sums.size());
  res.options = options;
  res.options.progress = nullptr;
  const int n = points.n, m = res.realizations;
  const double nd = n;

  if (options.measures & kPcfMeasure) {
    const int bins = options.bins;
    PcfResult& p = res.pcf;
    p.pairs.assign(std::size_t(bins), 0);
    p.g.assign(std::size_t(bins), 0);
    p.gSd.assign(std::size_t(bins), 0);
    const double pairCount = nd * (nd - 1) / 2;
    std::vector<double> perRealization(static_cast<std::size_t>(m));
    for (int b = 0; b < bins; ++b) {
      const double lo = b / (2.0 * bins), hi = (b + 1) / (2.0 * bins);
      p.rLow.push_back(lo);
      p.rHigh.push_back(hi);
      // The expected count of a bin for uniform random points: pairs × the annulus's area (r ≤ ½ lies on the
      // torus without overlap), so g ≡ 1 for them.
      const double expected = pairCount * std::numbers::pi * (hi * hi - lo * lo);
      for (int r = 0; r < m; ++r) {
        p.pairs[std::size_t(b)] += sums[std::size_t(r)].pairs[std::size_t(b)];
        perRealization[std::size_t(r)] = double(sums[std::size_t(r)].pairs[std::size_t(b)]) / expected;
      }
      const Spread s = spreadOf(perRealization);
      p.g[std::size_t(b)] = s.mean;
      p.gSd[std::size_t(b)] = s.sd;
    }
  }

  if (options.measures & kDiscrepancyMeasure) {
    for (unsigned q = 0; q < gpu::kDiscrepancyKinds; ++q) res.discrepancy[q].resize(std::size_t(m));
    for (int r = 0; r < m; ++r) {
      // O(N) terms on the host: Σ B(x_i) and the diagonal Σ K(x_i, x_i), compensated, in i order.
      Compensated single[gpu::kDiscrepancyKinds], diag[gpu::kDiscrepancyKinds];
      for (int i = 0; i < n; ++i) {
        const double x[2] = {toUnit(points.x(r, i)), toUnit(points.y(r, i))};
        double b[gpu::kDiscrepancyKinds] = {1, 1, 0, 1, 1};
        for (double v : x) {
          const double h = std::abs(v - 0.5);
          b[0] *= (1 - v * v) / 2;
          b[1] *= 1 + 0.5 * h - 0.5 * h * h;
          b[3] *= 1 + 2 * v - 2 * v * v;
          b[4] *= (3 - v * v) / 2;
        }
        double k[gpu::kDiscrepancyKinds];
        pairKernels(x[0], x[1], x[0], x[1], k);
        for (unsigned q = 0; q < gpu::kDiscrepancyKinds; ++q) single[q].add(b[q]), diag[q].add(k[q]);
      }
      // A = ∫∫ K; the wrap-around kernel integrates to A over x_j for every x_i, so its B terms add to N·A.
      const double a[gpu::kDiscrepancyKinds] = {1.0 / 9, 169.0 / 144, 16.0 / 9, 16.0 / 9, 16.0 / 9};
      const double scale[gpu::kDiscrepancyKinds] = {1, 1, 1, 4, 1};  // the symmetric kernel is 2^d Π(1 − |Δ|)
      for (unsigned q = 0; q < gpu::kDiscrepancyKinds; ++q) {
        const double pairSum = diag[q].value() + 2 * sums[std::size_t(r)].upper[q];
        const double singleTerm = q == 2 ? 2 * a[q] : 2 * single[q].value() / nd;
        const double d2 = a[q] - singleTerm + scale[q] * pairSum / (nd * nd);
        res.discrepancy[q][std::size_t(r)] = std::sqrt(std::max(d2, 0.0));
      }
    }
    for (unsigned q = 0; q < gpu::kDiscrepancyKinds; ++q) res.discrepancySpread[q] = spreadOf(res.discrepancy[q]);
  }

  if (options.measures & kMinDistanceMeasure) {
    const double dmax = hexagonalDistance(n);
    for (int r = 0; r < m; ++r) {
      const double d = std::sqrt(double(sums[std::size_t(r)].minDistance2)) * kUnit;
      res.minDistance.push_back(d);
      res.relativeRadius.push_back(d / dmax);
    }
    res.minDistanceSpread = spreadOf(res.minDistance);
    res.relativeRadiusSpread = spreadOf(res.relativeRadius);
  }
  res.sums = std::move(sums);
  return res;
}

MeasuresResult computeMeasuresCpu(const PointSet& points, const MeasureOptions& options) {
  validateMeasureOptions(options, points.n);
  const auto start = std::chrono::steady_clock::now();
  std::vector<PairSums> sums;
  for (int r = 0; r < points.realizations; ++r) sums.push_back(pairSumsCpu(points, r, options));
  const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  MeasuresResult res = finalizeMeasures(points, std::move(sums), options);
  res.pairMs = ms;
  return res;
}

}  // namespace stochspec
