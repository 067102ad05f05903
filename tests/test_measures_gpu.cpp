// The spatial measures on the device against their CPU twin, bit for bit: several strategies, sizes that end
// inside a tile, a workgroup and a dispatch, and blockings that split the rows and columns differently.
#include <gtest/gtest.h>

#include <tuple>

#include "gpu_fixture.h"
#include "measures/measures.h"
#include "samplers/gpu_samplers.h"

namespace stochspec {
namespace {

class Measures : public GpuTest {};

void expectSameAsTwin(const PointSet& points, const MeasuresResult& gpu, const MeasureOptions& options) {
  ASSERT_EQ(gpu.sums.size(), std::size_t(points.realizations));
  for (int r = 0; r < points.realizations; ++r) {
    const PairSums cpu = pairSumsCpu(points, r, options);
    EXPECT_EQ(gpu.sums[std::size_t(r)].pairs, cpu.pairs) << "realization " << r;
    EXPECT_EQ(gpu.sums[std::size_t(r)].minDistance2, cpu.minDistance2) << "realization " << r;
    for (unsigned q = 0; q < gpu::kDiscrepancyKinds; ++q)
      EXPECT_EQ(gpu.sums[std::size_t(r)].upper[q], cpu.upper[q]) << "realization " << r << ", kind " << q;
  }
}

TEST_F(Measures, DeviceEqualsTheTwinBitForBit) {
  for (const char* key : {"random", "jitter", "sobol.owen", "poisson"}) {
    const int n = std::string(key) == "jitter" ? 324 : 333;  // 333: not a whole tile, workgroup or dispatch
    const PointSet points = samplePoints(*ctx_, makeRun(key, n, 4), 2);
    MeasureOptions options;
    options.bins = 64;
    const MeasuresResult gpu = computeMeasures(*ctx_, points, options);
    expectSameAsTwin(points, gpu, options);
    // The finalized measures come from the same host code: equal too.
    const MeasuresResult cpu = computeMeasuresCpu(points, options);
    EXPECT_EQ(gpu.discrepancy, cpu.discrepancy) << key;
    EXPECT_EQ(gpu.minDistance, cpu.minDistance) << key;
    EXPECT_EQ(gpu.pcf.g, cpu.pcf.g) << key;
  }
}

TEST_F(Measures, BlockingDoesNotChangeTheResult) {
  const PointSet points = samplePoints(*ctx_, makeRun("random", 1500, 8), 1);
  MeasureOptions options;
  options.bins = 512;  // the largest histogram
  const MeasuresResult whole = computeMeasures(*ctx_, points, options);
  expectSameAsTwin(points, whole, options);
  // The last two cut every block into several submissions (one dispatch each, or a few): the row state carries
  // across them and the histogram is read and cleared after each, as above N ≈ 23 000 with the default 2²⁸ pairs.
  for (auto [rows, cols, pairs] : {std::tuple{100, 256, 0}, std::tuple{64, 512, 0}, std::tuple{1000, 256, 0},
                                   std::tuple{0, 256, 1}, std::tuple{700, 256, 300000}}) {
    options.blockRows = rows, options.cols = cols, options.submissionPairs = pairs;
    int submissions = 0;
    double last = 0;
    options.progress = [&](double done) { last = done, ++submissions; };
    const MeasuresResult blocked = computeMeasures(*ctx_, points, options);
    EXPECT_EQ(blocked.sums, whole.sums) << rows << " rows, " << cols << " columns, " << pairs << " pairs";
    EXPECT_DOUBLE_EQ(last, 1.0);
    if (pairs > 0) {
      EXPECT_GE(submissions, 4) << rows << " rows, " << pairs << " pairs";
    }
  }
}

TEST_F(Measures, EachMeasureAloneAndTinySets) {
  const PointSet two = samplePoints(*ctx_, makeRun("random", 2, 1), 3);
  for (unsigned m : {unsigned(kPcfMeasure), unsigned(kDiscrepancyMeasure), unsigned(kMinDistanceMeasure)}) {
    MeasureOptions options;
    options.measures = m;
    options.bins = 7;
    expectSameAsTwin(two, computeMeasures(*ctx_, two, options), options);
  }
  const PointSet one = samplePoints(*ctx_, makeRun("random", 1, 1), 2);
  MeasureOptions disc;
  disc.measures = kDiscrepancyMeasure;
  const MeasuresResult r = computeMeasures(*ctx_, one, disc);
  expectSameAsTwin(one, r, disc);
  EXPECT_EQ(r.sums[0].upper[0], 0.0);  // no pairs
  EXPECT_GT(r.discrepancy[0][0], 0.0);
}

}  // namespace
}  // namespace stochspec
