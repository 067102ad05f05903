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

struct SpectrumOptions {
  int k = 512;                 // frequency grid K×K (even)
  int realizations = 1;        // M
  int batch = 0;               // realizations per submission; 0 = as many as the buffer limits allow (≤ 64)
  bool keepAllPoints = false;  // keep every realization's points (for --dump-points); realization 0 is always kept
  std::function<void(int done, int total)> progress;
};

struct SpectrumResult {
  SpectrumStats stats;
  PointSet points;                      // realization 0, or all realizations with keepAllPoints
  std::map<std::string, double> gpuMs;  // per stage, summed over batches (timestamps)
  int batch = 0;
  double wallMs = 0;
};

// Throws Error(Exit::usage) if the workload cannot be batched within the device limits.
SpectrumResult computeSpectrum(vk::Context& ctx, const SamplerRun& run, const SpectrumOptions& options);

// The same pipeline on the user's own points (all realizations of `points`, uploaded batch by batch).
SpectrumResult computeSpectrumOfPoints(vk::Context& ctx, const PointSet& points, const SpectrumOptions& options);

// Stages that make up the spectrum computation proper (the per-realization time reported everywhere).
inline const char* const kSpectrumStages[] = {"phasors", "outer_product", "accumulate"};

}  // namespace stochspec
