// The renderer on the device: one pipeline per combination of effects (specialization constants), the scene
// and its sampling domains in storage buffers, rows dispatched in bands. The device writes each estimate of each
// pixel in fp32; the host accumulates them in estimate order per pixel, in fp64 (render/pixel_stats.h).
#pragma once

#include <cstdint>
#include <functional>
#include <map>

#include "render/cpu_render.h"
#include "render/pixel_stats.h"
#include "shard/shard.h"
#include "vk/context.h"
#include "vk/program.h"

namespace stochspec {

struct GpuRender {
  PixelStats stats;         // the Welford state of the estimates rendered
  Image image;              // stats' means in fp32
  double milliseconds = 0;  // device time of the render dispatches (timestamps), pipeline warm-up excluded
};

// Called after each submission that leaves work to do, with the state so far, where it stands and the device time
// so far: the caller decides whether a checkpoint is due.
using RenderCheckpointFn = std::function<void(const PixelStats& soFar, RenderProgress at, double milliseconds)>;

// Keeps one pipeline per combination of effects: compiling one takes about 3 s on lavapipe without Mesa's shader
// cache, and a comparison sheet renders the same combination dozens of times.
class GpuRenderer {
 public:
  explicit GpuRenderer(vk::Context& ctx) : ctx_(ctx) {}
  ~GpuRenderer();
  GpuRenderer(const GpuRenderer&) = delete;
  GpuRenderer& operator=(const GpuRenderer&) = delete;
  // Estimates [first, first + count) of every pixel (estimate e of a pixel is the same whatever range holds
  // it: its sample streams are counter based per (pixel, e)); by default all setup.spp of them.
  GpuRender render(const RenderSetup& setup);
  // `from` (if any) continues an interrupted render of the same range to bitwise the uninterrupted state.
  GpuRender render(const RenderSetup& setup, RealizationRange estimates, const RenderResume* from = nullptr,
                   const RenderCheckpointFn& checkpoint = {});

 private:
  vk::Context& ctx_;
  std::map<std::uint32_t, vk::Program> programs_;  // by bit mask of the effects that are on
};

// One render with a renderer of its own.
GpuRender renderOnGpu(vk::Context& ctx, const RenderSetup& setup);

// The estimates of `estimates` in `parts` parts (shard/shard.h's partRange within the range), each from a fresh
// state, folded in part order with Chan's update: bitwise what merging `parts` shards of that range gives. `from`
// and `checkpoint` as GpuRenderer::render's, in one part only (Error(Exit::internal) otherwise).
GpuRender renderInParts(GpuRenderer& renderer, const RenderSetup& setup, RealizationRange estimates, int parts,
                        const RenderResume* from = nullptr, const RenderCheckpointFn& checkpoint = {});

}  // namespace stochspec
