// CPU twin of shaders/render/render.comp in fp64: the same sample points (fixed point, bit for bit where the
// samplers' twins are), the same estimator, and the same effects compiled in or out.
#pragma once

#include <array>
#include <vector>

#include "io/image_files.h"
#include "render/effects.h"
#include "shard/shard.h"

namespace stochspec {

// The Welford state (per channel r, g, b: mean, m2) of estimates [first, first + count) of pixel (x, y),
// accumulated as the device's are (render/pixel_stats.h).
std::array<double, 6> renderPixelStatsOnCpu(const RenderSetup& setup, int x, int y, RealizationRange estimates);
// The mean of all setup.spp estimates.
std::array<double, 3> renderPixelOnCpu(const RenderSetup& setup, int x, int y);
Image renderOnCpu(const RenderSetup& setup);

// A device image against the twin. fp32 rounding moves sample positions by ~1e-7: an estimate whose ray grazes
// an edge can then land on the other side, moving its pixel by up to (brightest radiance in the scene)/spp. A
// pixel agrees when it is within 1e-4·max(1, |twin|), flips when it is within that one-estimate bound, and
// mismatches otherwise; the comparison passes with no mismatch and at most one pixel in 16 flipped.
struct TwinComparison {
  int pixels = 0, flips = 0, mismatches = 0;
  double maxDiff = 0;
  bool passed() const { return mismatches == 0 && 16 * flips <= pixels; }
};
// `spread` = 0 compares every pixel, otherwise a spread×spread lattice of them. `gpu` holds the means of
// `estimates` (by default all setup.spp), and the one-estimate bound is (brightest radiance)/estimates.count.
TwinComparison compareWithTwin(const RenderSetup& setup, const Image& gpu, int spread);
TwinComparison compareWithTwin(const RenderSetup& setup, const Image& gpu, int spread, RealizationRange estimates);

}  // namespace stochspec
