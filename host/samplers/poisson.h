// Poisson disk sampling by dart throwing on the torus, on the host (documented: the GPU has no twin yet).
#pragma once

#include <cstdint>

#include "samplers/sampler_key.h"

namespace stochspec {

// Minimum toroidal distance for n points at relative radius ρ: ρ · r_max, r_max = √(2 / (√3 n)) (hexagonal).
double poissonMinDistance(int n, double relativeRadius);

// Writes n points (fixed point, interleaved) of one realization. Candidates are the counter-based words
// randomWords(seed, realization, attempt, 1 + pass), so the set is a pure function of (seed, realization).
// Throws Error(Exit::usage) if the disk cannot be filled within a bounded number of attempts.
void poissonDisk(const SamplerRun& run, std::uint32_t realization, std::uint32_t* out);

}  // namespace stochspec
