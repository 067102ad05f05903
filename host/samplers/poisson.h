// Poisson disk sampling on the torus, on the host (documented: the GPU has no twin yet): dart throwing at a fixed
// N (`poisson[:ρ]`) and a maximal set conditioned on N points (`poisson.maximal`, docs/hypotheses.md).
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

// The relative radius at which a maximal set of random sequential adsorption has N points on average in the
// large-N limit: √(2√3·θ/π) for the saturation coverage θ = 0.547 of discs of diameter r (Hinrichsen, Feder and
// Jøssang 1986).
inline constexpr double kMaximalRelativeRadius = 0.77668;

// A maximal Poisson disk set of n points: no point of the torus is at distance ≥ r from all of them. Each try
// throws darts uniformly into the uncovered area (Gamito and Maddock's refinement of the cells not yet covered by
// one disc) until none is left; a try that does not end with exactly n points is discarded. Try t = 0, 1, … uses
// the candidates randomWords(seed, realization, counter, kMaximalBlock + t) and a radius that starts at
// kMaximalRelativeRadius and is multiplied by (M/n)^(1/(2(t+1))) after a try with M points (the count scales as
// 1/r²; the shrinking step lets r settle where the mean count is n). Writes the points and returns the r of the
// set. Throws Error(Exit::usage) if no try of a bounded number has n points.
inline constexpr std::uint32_t kMaximalBlock = 64;
double maximalPoissonDisk(const SamplerRun& run, std::uint32_t realization, std::uint32_t* out);

}  // namespace stochspec
