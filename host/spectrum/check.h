// The check every run makes: GPU points against the CPU twin, GPU statistics against an fp64 direct sum at a
// set of frequencies (DC, the grid's corners and aliases, seeded random ω) over all realizations.
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "samplers/sampler_key.h"
#include "spectrum/gpu_spectrum.h"

namespace stochspec {

struct CheckResult {
  bool passed = true;
  double pointsMaxDiff = 0;  // toroidal distance, the first realization computed; must be 0
  int frequencies = 0;
  double meanMaxError = 0, periodogramMaxError = 0, varianceMaxError = 0;  // the last two relative to max(1, ref)
  std::string worstFrequency;
  std::vector<std::string> failures;
  double meanTolerance = 2e-6, momentTolerance = 1e-4;  // those applied (wider for the NUFFT: nufftCheckTolerances)
  std::string skipped;  // why the spectrum comparison was not made (workload too large to twin on the CPU)
};

// Tolerances: mean 2e-6 absolute; periodogram and variance 1e-4 · max(1, |reference|).
inline constexpr double kMeanTolerance = 2e-6, kMomentTolerance = 1e-4;

// The NUFFT is accurate to δ = 10ε in S (docs/nufft.md), so the mean gets max(2e-6, δ); the periodogram N⟨|S|²⟩
// moves by at most 2N|S|δ + Nδ², which is 2√N·δ + Nδ² of max(1, reference): the moments get max(1e-4, that).
void nufftCheckTolerances(double tolerance, int n, double& mean, double& moment);

// The statistics of the points `all` (every realization) against an fp64 direct sum; `seed` picks the random ω.
CheckResult checkStatistics(const PointSet& all, std::uint32_t seed, int k, const SpectrumStats& stats,
                            double meanTolerance = kMeanTolerance, double momentTolerance = kMomentTolerance);

// Both checks for a sampler run: the twin's points, then its statistics.
CheckResult checkAgainstCpu(const SamplerRun& run, const SpectrumOptions& options, const SpectrumResult& result);

// The check of the user's points (analyze): realizations [options.first, options.first + options.realizations)
// of `all` against the direct sum at seed 1's frequencies, so that every analysis of the same points checks the
// same ω.
CheckResult checkAgainstPoints(const PointSet& all, const SpectrumOptions& options, const SpectrumResult& result);

// The check as every manifest records it ("check": passed, the errors, the tolerances, what failed or was skipped).
nlohmann::json checkResultJson(const CheckResult& check);

}  // namespace stochspec
