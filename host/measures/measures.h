// Spatial measures of point sets on the unit torus, reported beside spectra: the pair correlation function g(r),
// the L2 discrepancies and the minimum distance (docs/measures.md). One O(N²) pass over the pairs i < j of each
// realization computes the parts that need every pair (PairSums), on the device (shaders/measures/pairs.comp) or
// on the CPU twin, bit for bit the same; finalizeMeasures turns them into the measures on the host.
#pragma once

#include <array>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "samplers/point_set.h"
#include "shared.h"

namespace stochspec {

namespace vk {
struct Context;
}  // namespace vk

// Which measures a pass computes (a bit mask, the shader's specialization constant).
enum MeasureBits : unsigned {
  kPcfMeasure = gpu::kMeasurePcf,
  kDiscrepancyMeasure = gpu::kMeasureDiscrepancy,
  kMinDistanceMeasure = gpu::kMeasureMinDistance,
  kAllMeasures = kPcfMeasure | kDiscrepancyMeasure | kMinDistanceMeasure,
};
// "pcf,discrepancy,mindist" → bits; throws Error(Exit::usage) on an unknown or repeated name, or an empty list.
unsigned parseMeasures(const std::string& list);
std::string measuresName(unsigned measures);  // the same list, in this order

// The L2 discrepancies in closed form (Warnock; Hickernell 1998; the generalized one as in Lemieux 2009, p. 185),
// each D² = A − (2/N) Σ_i B(x_i) + (1/N²) Σ_i Σ_j K(x_i, x_j) with a product kernel K over the two axes.
enum class DiscrepancyKind { l2star, centered, wraparound, symmetric, generalized };
inline constexpr DiscrepancyKind kDiscrepancyKinds[] = {DiscrepancyKind::l2star, DiscrepancyKind::centered,
                                                        DiscrepancyKind::wraparound, DiscrepancyKind::symmetric,
                                                        DiscrepancyKind::generalized};
const char* discrepancyName(DiscrepancyKind kind);  // "l2star", "centered", "wraparound", "symmetric", "generalized"
DiscrepancyKind parseDiscrepancyKind(const std::string& name);  // throws Error(Exit::usage)
// E[D²] for N independent uniform points: (K(x,x) integrated − K integrated over both) / N.
double randomDiscrepancySquared(DiscrepancyKind kind, int n);

struct MeasureOptions {
  unsigned measures = kAllMeasures;
  int bins = 100;  // pair-correlation bins of width Δr = 1/(2·bins) over r ∈ [0, ½), in [1, kMeasureMaxBins]
  std::function<void(double done)> progress;  // fraction of all pairs done, after each submission
  // Rows per block, columns per dispatch and pairs per submission (0: as the device limits allow; tests make them
  // small to exercise the blocking, and a block's row state carried across submissions). Results do not depend
  // on them.
  int blockRows = 0;
  int cols = 0;
  long long submissionPairs = 0;
};

// Throws Error(Exit::usage) for bad options or a point count the measures do not take (N < 2 for pcf and
// mindist), naming the option as the CLI does.
void validateMeasureOptions(const MeasureOptions& options, int n);

// What the O(N²) pass gives for one realization. Distances are exact: squared toroidal distances between the
// fixed-point coordinates, in units of 2⁻⁶⁴.
struct PairSums {
  std::vector<std::uint64_t> pairs;  // pcf: pairs i < j with r_b ≤ d < r_b+1, r_b = b·Δr (d ≥ ½ not counted)
  // discrepancy: Σ_{i<j} K(x_i, x_j) per kind (in kDiscrepancyKinds order): rows summed left to right in j with
  // Neumaier compensation, each row rounded to sum + compensation, the rows summed in i order the same way.
  std::array<double, gpu::kDiscrepancyKinds> upper{};
  std::uint64_t minDistance2 = ~0ull;  // mindist: min over pairs of the squared distance (all ones for N = 1)
  bool operator==(const PairSums&) const = default;
};

// The exact squared bin edges: edges[b] = ceil((b·2³¹/bins)²), b = 0…bins (edges[bins] = 2⁶², r = ½), so that
// d ∈ [r_b, r_b+1) ⟺ edges[b] ≤ d² < edges[b+1] for every integer d².
std::vector<std::uint64_t> pcfEdges(int bins);

// The CPU twin of the device pass for realization r of `points`: the same operations in the same order.
PairSums pairSumsCpu(const PointSet& points, int r, const MeasureOptions& options);

struct PcfResult {
  std::vector<double> rLow, rHigh;   // bin edges
  std::vector<std::uint64_t> pairs;  // summed over realizations
  std::vector<double> g, gSd;        // mean over realizations and its sample standard deviation (0 for M = 1)
};

struct Spread {
  double mean = 0, sd = 0, min = 0, max = 0;  // sd: sample standard deviation over realizations (0 for M = 1)
};

struct MeasuresResult {
  int n = 0, realizations = 0;
  MeasureOptions options;
  std::vector<PairSums> sums;  // per realization
  PcfResult pcf;
  // Per kind, per realization: the discrepancy itself (the square root of D², D² rounded up to 0 if rounding
  // made it negative), and its spread over realizations.
  std::array<std::vector<double>, gpu::kDiscrepancyKinds> discrepancy;
  std::array<Spread, gpu::kDiscrepancyKinds> discrepancySpread;
  std::vector<double> minDistance, relativeRadius;  // per realization; relative radius d_min / d_max(N)
  Spread minDistanceSpread, relativeRadiusSpread;
  double pairMs = 0;  // wall time of the pair pass (device or CPU), all realizations
};

// d_max(N) = sqrt(2 / (√3 N)): the minimum distance of N points in a hexagonal packing of the unit torus.
double hexagonalDistance(int n);

// From the pair sums of every realization of `points` to the measures (host, fp64).
MeasuresResult finalizeMeasures(const PointSet& points, std::vector<PairSums> sums, const MeasureOptions& options);

// Every realization of `points` on the device: blocks of rows within the device's storage-buffer range, so any
// N whose points fit one buffer runs (throws Error(Exit::usage) otherwise). Validates the options first.
MeasuresResult computeMeasures(vk::Context& ctx, const PointSet& points, const MeasureOptions& options);
// The same on the CPU twin (O(N²) per realization: for tests and small sets).
MeasuresResult computeMeasuresCpu(const PointSet& points, const MeasureOptions& options);

}  // namespace stochspec
