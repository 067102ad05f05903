// CPU twins of the sampler shaders, written from the definitions: the same counter-based random words give
// the same points (bit for bit, except gjitter whose Gaussian is fp64 here and fp32 on the GPU).
#pragma once

#include <cstdint>

#include "samplers/point_set.h"
#include "samplers/sampler_key.h"

namespace stochspec {

// Realizations [first, first + count) of `run` (run.n already validated).
PointSet generatePoints(const SamplerRun& run, std::uint32_t first, int count);

}  // namespace stochspec
