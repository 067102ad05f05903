// CPU twins of the sampler shaders, written from the definitions: the same counter-based random words give
// the same points, bit for bit (tests/test_samplers_gpu.cpp).
#pragma once

#include <array>
#include <cstdint>

#include "samplers/point_set.h"
#include "samplers/sampler_key.h"

namespace stochspec {

// The scales both the device and the twin multiply by (computed once, in fp64): σ/k for the per-sample
// offsets of gjitter, bjitter and ugjitter (σ/N or σ for the `.n` and `.unit` readings, per axis σ/√2 more for
// `.radial`), and β/k for the shift of ugjitter.
double samplerJitterScale(const SamplerRun& run);
double samplerShiftScale(const SamplerRun& run);

// Bit i of x moved to bit 31 − i (GLSL bitfieldReverse): the base-2 radical inverse in fixed point.
std::uint32_t reverseBits(std::uint32_t x);

// Dimensions the index-based strategies provide per point (sequenceCoord's `d` < kSequenceDims): as many as
// shaders/samplers/sequence_tables.txt has (checked where cpu_samplers.cpp reads the tables).
inline constexpr int kSequenceDims = 8;

// Strata per axis and offset scales of a grid-based strategy. For a 2D set of n = k² points (gridScales): k,
// σ/k, β/k. The 1D form of n points is the x axis of a grid with k = n (σ/n, β/n).
struct GridScales {
  std::uint32_t k = 1;
  double jitter = 0, shift = 0;
};
GridScales gridScales(const SamplerRun& run);

// Point j of a realization of a grid-based strategy (samplers/stratified_point.glsl).
std::array<std::uint32_t, 2> stratifiedPoint(const SamplerSpec& spec, std::uint32_t seed, const GridScales& g,
                                             std::uint32_t realization, std::uint32_t j);

// Coordinate d of point j of an n-point realization of an index-based strategy (samplers/sequence_point.glsl).
std::uint32_t sequenceCoord(const SamplerSpec& spec, std::uint32_t seed, std::uint32_t n, std::uint32_t realization,
                            std::uint32_t j, std::uint32_t d);

// Kensler's hash permutation of [0, l): image of i under the permutation picked by `seed`.
std::uint32_t permuteIndex(std::uint32_t i, std::uint32_t l, std::uint32_t seed);

// Realizations [first, first + count) of `run` (run.n already validated).
PointSet generatePoints(const SamplerRun& run, std::uint32_t first, int count);

}  // namespace stochspec
