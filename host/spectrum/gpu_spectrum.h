// The spectrum pipeline on the device: sampler → phasor tables → outer product → Welford accumulation, in
// batches of realizations, then a readback that fills the K×K grid using S(−ω) = conj S(ω).
#pragma once

#include <functional>
#include <map>
#include <memory>
#include <string>

#include "samplers/point_set.h"
#include "samplers/sampler_key.h"
#include "spectrum/accumulator.h"
#include "spectrum/nufft.h"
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
  int first = 0;         // index of the first realization (its random stream): a shard's part of a larger run
  int batch = 0;         // realizations per submission; 0 = as many as the buffer limits allow (≤ 64)
  Precision precision = Precision::exact32acc64;
  // direct: the exact sum; nufft: a type-1 NUFFT within `tolerance` of it (fp64 kernel, grid and FFT with
  // precision fp64, else fp32; docs/nufft.md); automatic: the cheaper by chooseMethod.
  Method method = Method::direct;
  double tolerance = 1e-6;
  Upsampling upsampling = Upsampling::automatic;  // the NUFFT's σ; automatic: the cheaper by the cost model
  std::shared_ptr<const CostModel> costModel;     // automatic's model; null: builtinCostModel()
  bool nufftFp32 = false;  // exact32-acc64's NUFFT in fp32 even where fp64 is cheaper (the bench's fp32 rows)
  int lanes = 0;           // outer-product workgroup size; 0 = kOpLanes (results do not depend on it)
  int tileCols = 0;        // outer-product tile columns, a multiple of kOpAlign; 0 = the mode's (results do not
                           // depend on it)
  // Bytes per storage buffer; 0: the device's range. Grids whose buffers exceed it are computed in bands of rows
  // (results do not depend on it; tests set less to exercise the bands).
  std::uint64_t storageLimit = 0;
  bool keepAllPoints = false;  // keep every realization's points (for --dump-points); realization 0 is always kept
  std::function<void(int done, int total)> progress;
  // Resuming: the state after the first resume->count realizations (a checkpoint), uploaded before the rest.
  const Accumulator* resume = nullptr;
  // Called with the state so far after a batch, at most every checkpointSeconds (none when empty).
  std::function<void(const Accumulator&)> checkpoint;
  double checkpointSeconds = 5;
};

// What `options` computes N points with: --method, or auto's choice by its cost model (and σ, by the same).
MethodChoice chooseMethod(const SpectrumOptions& options, int n);

// Stages that make up the spectrum computation proper (the per-realization time reported everywhere).
inline const char* const kSpectrumStages[] = {"phasors", "outer_product", "spread",    "convert",
                                              "fft",     "deconvolve",    "accumulate"};

struct SpectrumResult {
  Accumulator state;  // what stats is finalized from
  SpectrumStats stats;
  PointSet points;                      // the first realization computed, or all of them with keepAllPoints
  int pointsFirst = 0;                  // which realization points starts at (after options.first; > 0 on resume)
  std::map<std::string, double> gpuMs;  // per stage, summed over batches (timestamps)
  int batch = 0;
  int bands = 1;            // bands of frequency rows the grid was computed in (the storage-buffer range)
  NufftLayout nufftLayout;  // its fine grid's bands and column segments, when method is nufft
  double wallMs = 0;
  Method method = Method::direct;  // what ran (automatic resolved)
  std::string methodWhy;           // why: asked for, or auto's cost model
  NufftPlan nufft;                 // its kernel and grids, when method is nufft
  // The spectrum computation proper (kSpectrumStages: not the sampler), over all realizations: the time
  // reported everywhere, per realization.
  double spectrumMs() const;
};

// Realizations added batch by batch to one Welford state on the device. computeSpectrum adds all M at once; the
// live viewer adds a few per frame and reads the statistics between frames. Results do not depend on how the
// realizations were split (accumulate.comp updates in realization order). options.realizations caps the batch.
class SpectrumAccumulator {
 public:
  // Throws Error(Exit::usage) if one realization does not fit the device limits.
  SpectrumAccumulator(vk::Context& ctx, const SamplerRun& run, const SpectrumOptions& options);
  // The user's points: `points` must outlive the accumulator and hold every realization that will be added.
  SpectrumAccumulator(vk::Context& ctx, const PointSet& points, const SpectrumOptions& options);
  ~SpectrumAccumulator();
  SpectrumAccumulator(const SpectrumAccumulator&) = delete;
  SpectrumAccumulator& operator=(const SpectrumAccumulator&) = delete;

  int add(int count);  // adds the next min(count, batch()) realizations in one submission; returns how many
  int done() const;
  int batch() const;
  SpectrumResult result();  // statistics of the done() realizations so far (a readback), points and timings
  Accumulator state();      // the state alone (a readback): what checkpoints save

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// Throws Error(Exit::usage) if the workload cannot be batched within the device limits.
SpectrumResult computeSpectrum(vk::Context& ctx, const SamplerRun& run, const SpectrumOptions& options);

// The same pipeline on the user's own points (realizations [first, first + realizations) of `points`, uploaded
// batch by batch).
SpectrumResult computeSpectrumOfPoints(vk::Context& ctx, const PointSet& points, const SpectrumOptions& options);

// Multiplies and adds the outer product executes per realization (tiles' overhang not counted): two real ×
// complex multiply–adds per point, ωy ∈ [−K/2, 0] and ωx ∈ [−K/2, 0], each giving S at ±ωx.
double outerProductFlops(int n, int k);

}  // namespace stochspec
