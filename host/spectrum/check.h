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
  bool passed = true;        // nothing failed (the exit code); status() says whether all was compared
  double pointsMaxDiff = 0;  // toroidal distance, the first realization computed; must be 0
  int frequencies = 0;
  double meanMaxError = 0, periodogramMaxError = 0, varianceMaxError = 0;  // the last two relative to max(1, ref)
  std::string worstFrequency;
  std::vector<std::string> failures;
  double meanTolerance = 2e-6, momentTolerance = 1e-4;  // those applied (checkTolerances)
  std::string skipped;  // why the spectrum comparison was not made (workload too large to twin on the CPU)
  std::string points;   // how the points were checked: "twin" (bit for bit), or what was checked instead

  // "failed" when anything failed, else "skipped" when the statistics were not compared, else "passed".
  const char* status() const;
};

// The fp32 spectra's tolerances (exact32, exact32-acc64): mean 2e-6 absolute; periodogram and variance
// 1e-4 · max(1, |reference|).
inline constexpr double kMeanTolerance = 2e-6, kMomentTolerance = 1e-4;

// Each mode's tolerances, from the largest error δ its arithmetic can make in one S (docs/numerics.md, "The
// in-run check"): the mean gets δ; the periodogram N⟨|S|²⟩ moves by at most 2N|S|δ + Nδ², which is
// 2√N·δ + Nδ² of max(1, reference), and the variance as much: the moments get that, at least `floor`.
// naive32: δ = 2π·K·2⁻²² (the fp32 phase 2π(ω·x) rounded, |ω·x| ≤ K), floor 1e-4; exact32 and exact32-acc64:
// δ = 2e-6, floor 1e-4; fp64: δ = 1e-12, floor 1e-10. The NUFFT is accurate to 10ε (docs/nufft.md): δ is at
// least that.
struct CheckTolerances {
  double mean = kMeanTolerance, moment = kMomentTolerance;
};
CheckTolerances checkTolerances(Precision precision, Method method, double nufftTolerance, int n, int k);

// The statistics of the points `all` (every realization) against an fp64 direct sum; `seed` picks the random ω.
CheckResult checkStatistics(const PointSet& all, std::uint32_t seed, int k, const SpectrumStats& stats,
                            CheckTolerances tolerances = {});

// Both checks for a sampler run: the twin's points, then its statistics. A host sampler's points are what the
// device received, so there is no twin to compare: Poisson disk's are checked for their minimum distance.
CheckResult checkAgainstCpu(const SamplerRun& run, const SpectrumOptions& options, const SpectrumResult& result);

// The check of the user's points (analyze): realizations [options.first, options.first + options.realizations)
// of `all` against the direct sum at seed 1's frequencies, so that every analysis of the same points checks the
// same ω.
CheckResult checkAgainstPoints(const PointSet& all, const SpectrumOptions& options, const SpectrumResult& result);

// The check as every manifest records it ("check": status, passed, the errors, the tolerances, what failed or was
// skipped, how the points were checked).
nlohmann::json checkResultJson(const CheckResult& check);

}  // namespace stochspec
