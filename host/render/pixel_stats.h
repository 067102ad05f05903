// A render's accumulator state: per pixel and channel, the Welford state (mean, m2) in fp64 of the estimates
// [first, first + count) of every pixel. What render shards hold and merge folds (docs/shards.md, payload
// `welford-image`).
#pragma once

#include <cstdint>
#include <vector>

#include "common/welford.h"
#include "io/image_files.h"

namespace stochspec {

struct PixelStats {
  int width = 0, height = 0;
  std::int64_t count = 0;      // estimates accumulated, the same for every pixel
  std::vector<double> values;  // row-major from the top row; per pixel r, g, b; per channel mean, m2

  static std::size_t valuesFor(int width, int height) { return 6 * std::size_t(width) * std::size_t(height); }
  // The means, rounded to fp32: the rendered image.
  Image image() const;
};

// Rows per band: the renderer (gpu_render.cpp) goes band by band from the top, each band's estimates in order, so
// a checkpoint of it stands at a band boundary.
inline constexpr int kRenderBandRows = 64;

// Where a render of a range of estimates stands after a submission: rows [0, rows) hold every estimate of the range,
// the band after them its first `estimates` (rows is a multiple of kRenderBandRows, or the height when all is done).
struct RenderProgress {
  int rows = 0, estimates = 0;
};
// A checkpoint to continue from: the state so far (the values of rows past `at` are zero), and its device time.
struct RenderResume {
  PixelStats stats;
  RenderProgress at;
  double milliseconds = 0;
};
// One channel's (mean, m2) at meanM2 takes estimate v, the n-th: the device's estimates (gpu_render.cpp) and the
// CPU twin's (cpu_render.cpp) are accumulated by the same arithmetic (common/welford.h).
inline void addEstimate(double* meanM2, double v, double n) { welfordAdd(meanM2[0], meanM2[1], v, n); }

// Chan et al.'s pairwise update, per pixel and channel, as spectrum/accumulator.h does for a spectrum's grid:
// `into` becomes the state of its estimates followed by those of `b`. An empty `into` becomes `b` exactly, so a
// merge of one shard is that shard. Throws Error(Exit::internal) for images of different sizes.
void mergeInto(PixelStats& into, const PixelStats& b);

}  // namespace stochspec
