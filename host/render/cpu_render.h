// CPU twin of shaders/render/render.comp in fp64: the same sample points (fixed point, bit for bit where the
// samplers' twins are), the same estimator, and the same effects compiled in or out.
#pragma once

#include <array>
#include <vector>

#include "io/image_files.h"
#include "render/effects.h"

namespace stochspec {

std::array<double, 3> renderPixelOnCpu(const RenderSetup& setup, int x, int y);
Image renderOnCpu(const RenderSetup& setup);

}  // namespace stochspec
