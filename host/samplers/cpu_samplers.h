// CPU twins of the sampler shaders, written from the definitions: the same counter-based random words give
// the same points (bit for bit, except gjitter whose Gaussian is fp64 here and fp32 on the GPU).
#pragma once

#include <cstdint>

#include "samplers/point_set.h"
#include "samplers/sampler_key.h"

namespace stochspec {

// The scales both the device and the twin multiply by (computed once, in fp64): σ/k for the per-sample
// offsets of gjitter, bjitter and ugjitter, and β/k for the shift of ugjitter.
double samplerJitterScale(const SamplerRun& run);
double samplerShiftScale(const SamplerRun& run);

// Bit i of x moved to bit 31 − i (GLSL bitfieldReverse): the base-2 radical inverse in fixed point.
std::uint32_t reverseBits(std::uint32_t x);

// Realizations [first, first + count) of `run` (run.n already validated).
PointSet generatePoints(const SamplerRun& run, std::uint32_t first, int count);

}  // namespace stochspec
