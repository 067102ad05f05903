// The renderer on the device: one pipeline per combination of effects (specialization constants), the scene
// and its sampling domains in storage buffers, rows dispatched in bands.
#pragma once

#include "render/cpu_render.h"
#include "vk/context.h"

namespace stochspec {

struct GpuRender {
  Image image;
  double milliseconds = 0;  // device time of the render dispatches (timestamps), pipeline warm-up excluded
};

GpuRender renderOnGpu(vk::Context& ctx, const RenderSetup& setup);

}  // namespace stochspec
