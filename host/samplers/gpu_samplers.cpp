#include "samplers/gpu_samplers.h"

#include <algorithm>
#include <bit>
#include <cstring>

#include "common/error.h"
#include "common/scope_exit.h"
#include "samplers/cpu_samplers.h"
#include "shared.h"

namespace stochspec {

gpu::SamplerPush samplerPush(const SamplerRun& run, std::uint32_t first) {
  gpu::SamplerPush push{};
  push.seed = run.seed;
  push.realization0 = first;
  push.n = std::uint32_t(run.n);
  push.k = std::uint32_t(std::max(1, gridSide(run.n)));
  const std::uint64_t jitter = std::bit_cast<std::uint64_t>(samplerJitterScale(run));
  const std::uint64_t shift = std::bit_cast<std::uint64_t>(samplerShiftScale(run));
  push.jitterLo = std::uint32_t(jitter), push.jitterHi = std::uint32_t(jitter >> 32);
  push.shiftLo = std::uint32_t(shift), push.shiftHi = std::uint32_t(shift >> 32);
  push.family = std::uint32_t(run.spec.family);  // the shaders number families as Family does (shared.h)
  push.flags = (run.spec.clamp ? gpu::kSamplerClamp : 0) | (run.spec.radial ? gpu::kSamplerRadial : 0);
  return push;
}

SamplerStage createSamplerStage(vk::Context& ctx) {
  SamplerStage s;
  s.random = vk::createProgram(ctx, "random", 1, sizeof(gpu::SamplerPush), {gpu::kSamplerGroup});
  s.stratified = vk::createProgram(ctx, "stratified", 1, sizeof(gpu::SamplerPush), {gpu::kSamplerGroup});
  s.sequences = vk::createProgram(ctx, "sequences", 1, sizeof(gpu::SamplerPush), {gpu::kSamplerGroup});
  return s;
}

void destroySamplerStage(vk::Context& ctx, SamplerStage& s) {
  vk::destroyProgram(ctx, s.random);
  vk::destroyProgram(ctx, s.stratified);
  vk::destroyProgram(ctx, s.sequences);
}

void recordSampler(vk::Context& ctx, const SamplerStage& stage, VkCommandBuffer cmd, const SamplerRun& run,
                   std::uint32_t first, int count, const vk::Buffer& points) {
  const vk::Program* program = nullptr;
  switch (familyKind(run.spec.family)) {
    case FamilyKind::random:
      program = &stage.random;
      break;
    case FamilyKind::grid:
      program = &stage.stratified;
      break;
    case FamilyKind::sequence:
      program = &stage.sequences;
      break;
    case FamilyKind::host: {
      PointSet set = generatePoints(run, first, count);
      std::memcpy(points.mapped, set.xy.data(), set.xy.size() * sizeof(std::uint32_t));
      return;
    }
  }
  const gpu::SamplerPush push = samplerPush(run, first);
  std::uint32_t groups = (push.n + gpu::kSamplerGroup - 1) / gpu::kSamplerGroup;
  vk::dispatch(ctx, cmd, *program, {&points}, &push, groups, std::uint32_t(count));
}

void warmUpSamplerStage(vk::Context& ctx, const SamplerStage& stage, VkCommandBuffer cmd, const vk::Buffer& points) {
  gpu::SamplerPush empty{};  // n = 0: every invocation returns at once
  empty.k = 1;
  vk::dispatch(ctx, cmd, stage.random, {&points}, &empty, 1);
  vk::dispatch(ctx, cmd, stage.stratified, {&points}, &empty, 1);
  vk::dispatch(ctx, cmd, stage.sequences, {&points}, &empty, 1);
}

PointSet samplePoints(vk::Context& ctx, const SamplerRun& run, int realizations, int first) {
  // Batches as large as the buffer range allows (capped like the spectrum's), and within the dispatch's y count.
  const std::uint64_t limit = std::min<std::uint64_t>(ctx.properties.limits.maxStorageBufferRange, 1ull << 26);
  const std::uint64_t bytes = 8 * std::uint64_t(run.n);
  const auto batch = int(std::min<std::uint64_t>(
      {limit / bytes, ctx.properties.limits.maxComputeWorkGroupCount[1], std::uint64_t(realizations)}));
  if (batch == 0)
    throw Error(Exit::usage,
                "N = " + std::to_string(run.n) + " needs a larger buffer than the device's storage-buffer range");
  SamplerStage stage = createSamplerStage(ctx);
  vk::Buffer points = vk::createBuffer(ctx, std::uint64_t(batch) * bytes, vk::Memory::host);
  ScopeExit release([&] {
    vk::destroyBuffer(ctx, points);
    destroySamplerStage(ctx, stage);
  });
  PointSet set;
  set.n = run.n;
  set.realizations = realizations;
  set.xy.reserve(2 * std::size_t(run.n) * std::size_t(realizations));
  for (int done = 0; done < realizations; done += batch) {
    const int count = std::min(batch, realizations - done);
    vk::submitAndWait(ctx, [&](VkCommandBuffer cmd) {
      recordSampler(ctx, stage, cmd, run, std::uint32_t(first + done), count, points);
      vk::computeBarrier(cmd);
    });
    const auto* words = static_cast<const std::uint32_t*>(points.mapped);
    set.xy.insert(set.xy.end(), words, words + 2 * std::size_t(count) * std::size_t(run.n));
  }
  return set;
}

}  // namespace stochspec
