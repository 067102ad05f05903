// Constants and push-constant blocks read by both GLSL (#include "shared.h") and C++.
// Only 32-bit scalars, so std430/push-constant layout equals the C++ layout with no padding rules to remember.
#ifndef STOCHSPEC_SHARED_H
#define STOCHSPEC_SHARED_H

#ifdef __cplusplus
#include <cstdint>
namespace stochspec::gpu {
using uint = std::uint32_t;
#define SS_CONST inline constexpr
#else
#define SS_CONST const
#endif

// Sampler families of the stratified shader (samplers/stratified.comp).
SS_CONST uint kStratGrid = 0u;     // cell centres
SS_CONST uint kStratUJitter = 1u;  // the whole grid shifted by one uniform toroidal offset per realization
SS_CONST uint kStratJitter = 2u;   // one uniform point per stratum
SS_CONST uint kStratGJitter = 3u;  // cell centres + Gaussian offsets (σ × spacing), wrapped

// Counter-based random numbers: value = hash(seed, realization, sample, dimension). A draw made once per
// realization (e.g. the shift of uniform jitter) uses this sample index.
SS_CONST uint kRealizationDraw = 0xffffffffu;

// Workgroup sizes (also specialization constant defaults).
SS_CONST uint kSamplerGroup = 64u;
SS_CONST uint kPhasorGroup = 64u;
SS_CONST uint kAccumulateGroup = 64u;

// Outer-product tiling: one workgroup covers kOpLanes·kOpCols columns × kOpRows rows of ω.
SS_CONST uint kOpLanes = 64u;
SS_CONST uint kOpCols = 8u;
SS_CONST uint kOpRows = 4u;

struct SamplerPush {
  uint seed;
  uint realization0;  // global index of the first realization in this batch
  uint n;             // points per realization
  uint k;             // strata per axis (n = k²) for stratified families
  uint family;
  float sigma;        // Gaussian σ as a fraction of the spacing 1/k
};

// Phasor tables: table[(r·n + j)·width + f] = exp(−2πi (f + freq0)·u_j·2⁻³²), for the x and y coordinate.
struct PhasorPush {
  uint n;
  uint width;       // frequencies per table row (K plus padding)
  int freq0;        // ω of column 0 (−K/2)
  uint realizations;
};

// S over a rectangle of ω for every realization of the batch: S[r][row][col], rows/cols relative to the
// region's origin (rowFreq0, colFreq0) in table coordinates.
struct OuterProductPush {
  uint n;
  uint width;       // phasor table row width
  uint rowStart;    // first row, as a table column index (ωy − freq0)
  uint colStart;    // first column, as a table column index (ωx − freq0)
  uint rows;
  uint cols;        // S is stored rows × cols per realization
  uint realizations;
  float invN;
};

// Welford update of the per-frequency state with `realizations` new spectra, in order.
struct AccumulatePush {
  uint count;         // number of spectra already accumulated
  uint elements;      // frequencies per spectrum (rows × cols)
  uint realizations;  // spectra in this batch
};

#ifdef __cplusplus
}  // namespace stochspec::gpu
#endif
#endif
