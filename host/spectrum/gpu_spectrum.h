// The spectrum pipeline on the device: sampler → phasor tables → outer product → Welford accumulation, in
// batches of realizations, then a readback that fills the K×K grid using S(−ω) = conj S(ω).
#pragma once

#include <functional>
#include <map>
#include <string>

#include "samplers/point_set.h"
#include "samplers/sampler_key.h"
#include "spectrum/stats.h"
#include "vk/context.h"

namespace stochspec {

// Precision modes of the spectrum stage, from cheapest to most accurate (docs/numerics.md, "Precision modes"):
//   naive32        phase 2π·(ω·x) rounded in fp32, driver sin/cos, fp32 sums and statistics
//   exact32        exact phase, our fp32 polynomials, fp32 block sums, fp32 chunk sums and statistics
//   exact32-acc64  as exact32, but chunks summed and statistics accumulated in fp64 (the default)
//   fp64           exact phase, fp64 polynomials, fp64 outer product, fp64 statistics
enum class Precision { naive32, exact32, exact32acc64, fp64 };
inline constexpr Precision kPrecisions[] = {Precision::naive32, Precision::exact32, Precision::exact32acc64,
                                            Precision::fp64};
const char* precisionName(Precision p);
Precision parsePrecision(const std::string& name);  // throws Error(Exit::usage)
bool needsFloat64(Precision p);

struct SpectrumOptions {
  int k = 512;           // frequency grid K×K (even)
  int realizations = 1;  // M
  int batch = 0;         // realizations per submission; 0 = as many as the buffer limits allow (≤ 64)
  Precision precision = Precision::exact32acc64;
  int lanes = 0;               // outer-product workgroup size; 0 = kOpLanes (results do not depend on it)
  bool keepAllPoints = false;  // keep every realization's points (for --dump-points); realization 0 is always kept
  std::function<void(int done, int total)> progress;
};

// Stages that make up the spectrum computation proper (the per-realization time reported everywhere).
inline const char* const kSpectrumStages[] = {"phasors", "outer_product", "accumulate"};

struct SpectrumResult {
  SpectrumStats stats;
  PointSet points;                      // realization 0, or all realizations with keepAllPoints
  std::map<std::string, double> gpuMs;  // per stage, summed over batches (timestamps)
  int batch = 0;
  double wallMs = 0;
  // The spectrum computation proper (kSpectrumStages: not the sampler), over all realizations: the time
  // reported everywhere, per realization.
  double spectrumMs() const;
};

// Throws Error(Exit::usage) if the workload cannot be batched within the device limits.
SpectrumResult computeSpectrum(vk::Context& ctx, const SamplerRun& run, const SpectrumOptions& options);

// The same pipeline on the user's own points (all realizations of `points`, uploaded batch by batch).
SpectrumResult computeSpectrumOfPoints(vk::Context& ctx, const PointSet& points, const SpectrumOptions& options);

// Multiplies and adds the outer product executes per realization (tiles' overhang not counted): two real ×
// complex multiply–adds per point, ωy ∈ [−K/2, 0] and ωx ∈ [−K/2, 0], each giving S at ±ωx.
double outerProductFlops(int n, int k);

}  // namespace stochspec
