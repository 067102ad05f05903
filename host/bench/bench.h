// `stochspec bench`: what accuracy costs in time on this device — every precision mode on the peer
// workloads (W1–W3, those the peers are timed on), timed with timestamps, errors against the fp64 CPU reference, and
// the device's own peak.
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "spectrum/gpu_spectrum.h"
#include "vk/context.h"

namespace stochspec {

struct BenchWorkload {
  std::string name;  // W1, W2, W3
  int n = 0, realizations = 0;
};

// W1 = (256, 20), W2 = (1024, 100), W3 = (4096, 20); quick: W1 and W2 with fewer realizations.
std::vector<BenchWorkload> benchWorkloads(bool quick);

// Best of several timed runs of bench/fma_peak.comp, GFLOP/s (multiply and add counted as two flops).
double measurePeakGflops(vk::Context& ctx);

// One bench row's configuration: a direct precision mode, or a NUFFT at a tolerance (fp32 kernel and FFT with
// exact32-acc64 statistics, or everything fp64) and upsampling σ (automatic: the built-in cost model's).
struct BenchMode {
  Precision precision = Precision::exact32acc64;
  Method method = Method::direct;
  double tolerance = 0;
  Upsampling upsampling = Upsampling::automatic;
  std::string name() const;  // the precision mode, or nufft32-EPS / nufft64-EPS, with -sSIGMA where σ is asked for
};

// Hard cases that separate the modes (one point at (½, ½), x = 1 − 2⁻²⁴, a 64×64 grid's aliases,
// 65 536 copies of one point), each the largest error over all frequencies against its closed form; a NUFFT row
// is held to 10ε.
struct HardCaseResult {
  std::string name;
  double error = 0, tolerance = 0;
  bool passed() const { return error <= tolerance; }
};
std::vector<HardCaseResult> benchHardCases(vk::Context& ctx, const BenchMode& mode);

struct BenchOptions {
  bool quick = false;
  bool direct = true, nufft = true;  // the families benched (--method direct|nufft|both)
  std::vector<double> tolerances;    // the NUFFT rows' ε (--tolerance); empty: the default ladder, none with quick
  std::vector<Upsampling> upsamplings = {Upsampling::automatic};  // each NUFFT ε at each of these σ (--upsampling)
  int k = 512;
  int repetitions = 3;
  std::uint32_t seed = 1;
};

// The NUFFT rows' ε: options.tolerances, or 1e-2, 1e-4, 1e-6 (fp32) and 1e-9, 1e-12 (fp64), or none with quick.
// An ε an fp32 NUFFT reaches (≥ 1e-6) runs in fp32, a smaller one in fp64.
std::vector<double> nufftTolerances(const BenchOptions& options);

// This device's cost model (spectrum/cost_model.h) fitted to a run's rows: each direct mode's ns per term from its
// row of the most points, each NUFFT stage's ns per unit of work as the median over the NUFFT rows of its
// precision; a constant no row measured stays the built-in one, and `source` says which were fitted.
CostModel fitCostModel(const nlohmann::json& rows, const std::string& device);

// Google Benchmark shaped JSON: {"context": {...}, "benchmarks": [one row per mode × workload], "hard_cases": …}.
nlohmann::json runBench(vk::Context& ctx, const BenchOptions& options);

// The markdown table of a runBench result.
std::string benchMarkdown(const nlohmann::json& bench);

}  // namespace stochspec
