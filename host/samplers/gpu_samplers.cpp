#include "samplers/gpu_samplers.h"

#include <cstring>

#include "samplers/cpu_samplers.h"
#include "shared.h"

namespace stochspec {

SamplerStage createSamplerStage(vk::Context& ctx) {
  SamplerStage s;
  s.random = vk::createProgram(ctx, "random", 1, sizeof(gpu::SamplerPush), {gpu::kSamplerGroup});
  s.stratified = vk::createProgram(ctx, "stratified", 1, sizeof(gpu::SamplerPush), {gpu::kSamplerGroup});
  return s;
}

void destroySamplerStage(vk::Context& ctx, SamplerStage& s) {
  vk::destroyProgram(ctx, s.random);
  vk::destroyProgram(ctx, s.stratified);
}

void recordSampler(vk::Context& ctx, const SamplerStage& stage, VkCommandBuffer cmd, const SamplerRun& run,
                   std::uint32_t first, int count, const vk::Buffer& points) {
  if (!run.spec.onGpu()) {
    PointSet set = generatePoints(run, first, count);
    std::memcpy(points.mapped, set.xy.data(), set.xy.size() * sizeof(std::uint32_t));
    return;
  }
  gpu::SamplerPush push{};
  push.seed = run.seed;
  push.realization0 = first;
  push.n = std::uint32_t(run.n);
  push.k = std::uint32_t(gridSide(run.n));
  push.sigma = float(run.spec.sigma);
  switch (run.spec.family) {
    case Family::grid:
      push.family = gpu::kStratGrid;
      break;
    case Family::ujitter:
      push.family = gpu::kStratUJitter;
      break;
    case Family::jitter:
      push.family = gpu::kStratJitter;
      break;
    default:
      push.family = gpu::kStratGJitter;
      break;
  }
  const vk::Program& program = run.spec.family == Family::random ? stage.random : stage.stratified;
  std::uint32_t groups = (push.n + gpu::kSamplerGroup - 1) / gpu::kSamplerGroup;
  vk::dispatch(ctx, cmd, program, {&points}, &push, groups, std::uint32_t(count));
}

void warmUpSamplerStage(vk::Context& ctx, const SamplerStage& stage, VkCommandBuffer cmd, const vk::Buffer& points) {
  gpu::SamplerPush empty{};  // n = 0: every invocation returns at once
  empty.k = 1;
  vk::dispatch(ctx, cmd, stage.random, {&points}, &empty, 1);
  vk::dispatch(ctx, cmd, stage.stratified, {&points}, &empty, 1);
}

}  // namespace stochspec
