// The renderer on the device: one pipeline per combination of effects (specialization constants), the scene
// and its sampling domains in storage buffers, rows dispatched in bands.
#pragma once

#include <cstdint>
#include <map>

#include "render/cpu_render.h"
#include "vk/context.h"
#include "vk/program.h"

namespace stochspec {

struct GpuRender {
  Image image;
  double milliseconds = 0;  // device time of the render dispatches (timestamps), pipeline warm-up excluded
};

// Keeps one pipeline per combination of effects: compiling one takes about 3 s on lavapipe without Mesa's shader
// cache, and a comparison sheet renders the same combination dozens of times.
class GpuRenderer {
 public:
  explicit GpuRenderer(vk::Context& ctx) : ctx_(ctx) {}
  ~GpuRenderer();
  GpuRenderer(const GpuRenderer&) = delete;
  GpuRenderer& operator=(const GpuRenderer&) = delete;
  GpuRender render(const RenderSetup& setup);

 private:
  vk::Context& ctx_;
  std::map<std::uint32_t, vk::Program> programs_;  // by bit mask of the effects that are on
};

// One render with a renderer of its own.
GpuRender renderOnGpu(vk::Context& ctx, const RenderSetup& setup);

}  // namespace stochspec
