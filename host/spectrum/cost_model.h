// `--method auto`'s cost model (docs/nufft.md): the time per realization of the direct sum and of the NUFFT,
// from constants per unit of work. The built-in constants were fitted on lavapipe; `stochspec bench` fits this
// device's from its own rows and writes them into bench.json, which `--cost-model FILE` reads back.
#pragma once

#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <string>

namespace stochspec {

struct NufftCost {
  double fftNs = 0;     // per nf²·log2(nf²): the batched, pruned 2D FFT of the fine grid (crop included)
  double gridNs = 0;    // per fine cell nf²: the conversion from fixed point and the deconvolution
  double spreadNs = 0;  // per kernel cell N·w²: the spreading
};

struct CostModel {
  std::map<std::string, double> directNs;  // per precision mode: ns per term N·(K/2 + 1)² of the direct sum
  NufftCost nufft32, nufft64;              // the fp32 and the fp64 NUFFT
  std::string source;                      // where the constants come from (written into every manifest)
};

// The constants fitted on lavapipe (llvmpipe, Mesa 22.3.6) on a 2-core AMD EPYC from W3 and W4 at K = 512.
const CostModel& builtinCostModel();

// Estimated ms per realization; `precision` is a precision mode's name (gpu_spectrum.h), fp64 picks nufft64.
double directCostMs(const CostModel& model, const std::string& precision, int n, int k);
// The NUFFT on a fine grid of nf = `fine` cells a side with a kernel of `width` cells (either upsampling).
double nufftCostMs(const CostModel& model, bool fp64, int n, int fine, int width);
// The smallest N at which the NUFFT (fp64 or fp32) with that fine grid and width is estimated to be cheaper than
// the direct sum on grid K in mode `precision`, or 0 if it never is (its per-point cost is the larger).
long long crossoverN(const CostModel& model, const std::string& precision, bool nufftFp64, int k, int fine, int width);

// {"source", "direct_ns_per_term": {mode: ns}, "nufft32"/"nufft64": {"fft_ns", "grid_ns", "spread_ns"}}.
nlohmann::json costModelJson(const CostModel& model);
// The "cost_model" object of a bench.json (or that object alone); every constant finite and positive, every
// precision mode present. Throws Error(Exit::input, "FILE: …") for anything else.
CostModel readCostModel(const std::filesystem::path& file);

}  // namespace stochspec
