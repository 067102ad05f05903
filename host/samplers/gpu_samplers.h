// The sampler stage on the device: one dispatch writes the fixed-point points of a batch of realizations.
#pragma once

#include "samplers/point_set.h"
#include "samplers/sampler_key.h"
#include "shared.h"
#include "vk/program.h"

namespace stochspec {

struct SamplerStage {
  vk::Program random, stratified, sequences;
};

// The push constants of the sampler shaders for realizations starting at `first`.
gpu::SamplerPush samplerPush(const SamplerRun& run, std::uint32_t first);

SamplerStage createSamplerStage(vk::Context& ctx);
void destroySamplerStage(vk::Context& ctx, SamplerStage& stage);

// Points of realizations [first, first + count) into `points` (host-visible, count·n uvec2). Device families
// record a dispatch into `cmd`; host families (poisson) are generated now into the mapped buffer.
void recordSampler(vk::Context& ctx, const SamplerStage& stage, VkCommandBuffer cmd, const SamplerRun& run,
                   std::uint32_t first, int count, const vk::Buffer& points);

// Compiles every pipeline of the stage on the driver (lavapipe compiles at the first dispatch) so that
// timestamps measure execution only.
void warmUpSamplerStage(vk::Context& ctx, const SamplerStage& stage, VkCommandBuffer cmd, const vk::Buffer& points);

// Realizations [first, first + realizations) from the sampler stage alone, read back: the points computeSpectrum
// uses for the same run. Throws Error(Exit::usage) if one realization does not fit the device's storage-buffer range.
PointSet samplePoints(vk::Context& ctx, const SamplerRun& run, int realizations, int first = 0);

}  // namespace stochspec
