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

// Hard cases that separate the modes (one point at (½, ½), x = 1 − 2⁻²⁴, a 64×64 grid's aliases,
// 65 536 copies of one point), each the largest error over all frequencies against its closed form.
struct HardCaseResult {
  std::string name;
  double error = 0, tolerance = 0;
  bool passed() const { return error <= tolerance; }
};
std::vector<HardCaseResult> benchHardCases(vk::Context& ctx, Precision precision);

struct BenchOptions {
  bool quick = false;
  int k = 512;
  int repetitions = 3;
  std::uint32_t seed = 1;
};

// Google Benchmark shaped JSON: {"context": {...}, "benchmarks": [one row per mode × workload], "hard_cases": …}.
nlohmann::json runBench(vk::Context& ctx, const BenchOptions& options);

// The markdown table of a runBench result.
std::string benchMarkdown(const nlohmann::json& bench);

}  // namespace stochspec
