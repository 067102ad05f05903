// Constants and push-constant blocks read by both GLSL (#include "shared.h") and C++.
// Only 32-bit scalars, so std430/push-constant layout equals the C++ layout with no padding rules to remember.
#ifndef STOCHSPEC_SHARED_H
#define STOCHSPEC_SHARED_H

#ifdef __cplusplus
#include <cstddef>
#include <cstdint>
namespace stochspec::gpu {
using uint = std::uint32_t;
#define SS_CONST inline constexpr
#else
#define SS_CONST const
#endif

// The sampling strategies, once for GLSL and C++: X(key name, GLSL name, number, kind). C++ expands the list
// into `enum class Family` and its kinds (samplers/sampler_key.h), GLSL into the constants kFamily<GLSL name> that
// the shaders dispatch on, so both read the same numbers (0, 1, … in order: C++ indexes tables by them). Kinds:
// random (samplers/random.comp), grid (k×k grid, samplers/stratified_point.glsl), sequence (index-based,
// samplers/sequence_point.glsl), host (made on the host, host/samplers/poisson.cpp). docs/developing.md lists
// the places a new entry needs.
#define SS_FAMILIES(X)                                                                                               \
  X(random, Random, 0u, random)         /* independent uniform points */                                             \
  X(grid, Grid, 1u, grid)               /* cell centres */                                                           \
  X(ujitter, UJitter, 2u, grid)         /* the whole grid shifted by one uniform toroidal offset per realization */  \
  X(jitter, Jitter, 3u, grid)           /* one uniform point per stratum */                                          \
  X(gjitter, GJitter, 4u, grid)         /* cell centres + Gaussian offsets (σ × spacing), wrapped or clamped */    \
  X(bjitter, BJitter, 5u, grid)         /* cell centres + uniform offsets in [−σ, σ) × spacing (or the disc) */ \
  X(ugjitter, UGJitter, 6u, grid)       /* grid shifted by β × one uniform offset per realization, then σ */      \
  X(rotgrid, RotGrid, 7u, grid)         /* the grid rotated by one random angle and shifted, per realization */      \
  X(sobol, Sobol, 8u, sequence)         /* unscrambled: realization r is points [r·n, (r + 1)·n) */                \
  X(sobolSkip, SobolSkip, 9u, sequence) /* unscrambled, from a random start index per realization */                 \
  X(sobolShift, SobolShift, 10u, sequence)     /* random digital shift */                                            \
  X(sobolLinear, SobolLinear, 11u, sequence)   /* random linear matrix scrambling (Matoušek) and digital shift */   \
  X(sobolOwen, SobolOwen, 12u, sequence)       /* nested uniform (Owen) scrambling per realization */                \
  X(halton, Halton, 13u, sequence)             /* Halton bases 2, 3, Owen scrambled per realization */               \
  X(hammersley, Hammersley, 14u, sequence)     /* (i/N, radical inverse of i), Owen scrambled per realization */     \
  X(lhs, Lhs, 15u, sequence)                   /* Latin hypercube: x in stratum j, y in stratum π(j), jittered */   \
  X(poisson, Poisson, 16u, host)               /* dart throwing at a minimum distance, N points */                   \
  X(poissonMaximal, PoissonMaximal, 17u, host) /* maximal Poisson disk conditioned on N points */

#ifndef __cplusplus
#define SS_FAMILY_CONSTANT(name, glslName, number, kind) const uint kFamily##glslName = number;
SS_FAMILIES(SS_FAMILY_CONSTANT)
#undef SS_FAMILY_CONSTANT
#endif

// What a sampler shader writes, every coordinate of every point, for a family number it has no branch for: a
// strategy missing from a shader then fails its twin test (tests/test_samplers_gpu.cpp) instead of silently
// running another strategy. (1 − 2⁻³² is a valid coordinate, but no strategy puts all N points there.)
SS_CONST uint kUnknownFamilyWord = 0xffffffffu;

// Bits of SamplerPush::flags: the key's modifiers that change what the shader computes.
SS_CONST uint kSamplerClamp = 1u;   // gjitter, bjitter `.clamp`: clamp offsets into the square, else wrap (torus)
SS_CONST uint kSamplerRadial = 2u;  // bjitter `.radial`: offsets uniform in the disc of radius σ·spacing
SS_CONST uint kDiscBlocks = 32u;    // blocks of random words bjitter.radial draws its candidates from, at most

// Base-3 digits of the Owen-scrambled Halton coordinate: 3²⁰ < 2³², so numerators fit in 32 bits.
SS_CONST uint kBase3Digits = 20u;
SS_CONST uint kBase3Power = 3486784401u;  // 3²⁰

// Counter-based random numbers: value = hash(seed, realization, sample, dimension). A draw made once per
// realization (e.g. the shift of uniform jitter) uses this sample index.
SS_CONST uint kRealizationDraw = 0xffffffffu;

// Workgroup sizes (also specialization constant defaults).
SS_CONST uint kSamplerGroup = 64u;
SS_CONST uint kPhasorGroup = 64u;
SS_CONST uint kAccumulateGroup = 64u;

// Samples per outer-product pass: phasor tables hold one chunk, so their size does not grow with N; the chunks'
// partial spectra are added in the spectrum's precision (fp64 in exact32-acc64 and fp64).
SS_CONST uint kSampleChunk = 256u;
// Inside a chunk, fp32 sums run over blocks of kOpBlock samples before joining the chunk's sum: rounding grows
// with the length of a sum of equal terms (a lattice alias), so two short levels keep it near 1e-7. Tables are
// padded with zero phasors to whole blocks, so a block's loop has a fixed trip count.
SS_CONST uint kOpBlock = 16u;
// Samples summed per trip of that loop: each trip writes its loop-carried sums once (on CPU drivers a masked
// blend, a store and a load per write), so several samples share one write.
SS_CONST uint kOpUnroll = 2u;

// Outer-product tiling: each lane owns kOpRows × kOpCols frequencies (ωx ≤ 0; their mirrors −ωx come with them),
// fp64 kOpRows × kOpAlign (host/spectrum/gpu_spectrum.cpp); kOpLanes lanes per workgroup. The workgroup width and
// the tile's columns are specialization constants.
SS_CONST uint kOpLanes = 64u;
SS_CONST uint kOpCols = 8u;
SS_CONST uint kOpRows = 4u;
// Phasor tables are read in packs of 4 fp32 (2 fp64) phasors: the table width is padded to a multiple of
// kOpAlign, and kOpRows and kOpCols are multiples of it, so every tile starts on a pack boundary.
SS_CONST uint kOpAlign = 4u;

// Scales are doubles computed once on the host (passed as two 32-bit halves), so that the device and its CPU
// twin multiply by the same value: offsets that need no transcendental function then agree bit for bit.
struct SamplerPush {
  uint seed;
  uint realization0;  // global index of the first realization in this batch
  uint n;             // points per realization
  uint k;             // strata per axis (n = k²) for stratified families
  uint family;        // Family's number (kFamily*)
  uint jitterLo;      // σ/k: per-sample offset scale (gjitter, bjitter, ugjitter)
  uint jitterHi;
  uint shiftLo;  // β/k: shift scale of ugjitter
  uint shiftHi;
  uint flags;  // kSamplerClamp | kSamplerRadial
};

// Phasor tables of one sample chunk: table[(r·samples + i)·width + f] = exp(−2πi (f + freq0)·u·2⁻³²) for the
// point j = sample0 + i of realization r (i < points; 0 for the padding i ≥ points), one table for x and one
// for y.
struct PhasorPush {
  uint n;        // points per realization (stride of the points buffer)
  uint sample0;  // first point of the chunk
  uint samples;  // table rows per realization: points rounded up to whole kOpBlocks
  uint points;   // points in the chunk
  uint width;    // frequencies per table row: ω ∈ [−K/2, 0], padded to kOpAlign
  int freq0;     // ω of column 0 (−K/2)
  uint realizations;
};

// S for one band of rows ωy ∈ [−K/2 + row0, −K/2 + row0 + rows) × ωx ∈ [−K/2, K/2] for every realization of
// the batch (outer_product.comp), from tables of ω ∈ [−K/2, 0]: S[r][row][c] with ωy = row0 + row − K/2,
// ωx = c − K/2 (2·cols − 1 columns). Chunk 0 stores, later chunks add. A grid whose state or spectra exceed the
// device's storage-buffer range is computed band by band (host/spectrum/gpu_spectrum.cpp); else one band.
struct OuterProductPush {
  uint samples;     // table rows per realization, a multiple of kOpBlock
  uint accumulate;  // 0: S = chunk sum / N; 1: S += chunk sum / N
  uint width;       // phasor table row width (≥ cols, a multiple of kOpAlign)
  uint rows;        // rows of the band (all: K/2 + 1)
  uint cols;        // ωx ∈ [−K/2, 0]: K/2 + 1
  uint realizations;
  uint n;     // points per realization: S is normalized by 1/N
  uint row0;  // the band's first row, a multiple of kOpAlign
};

// Welford update of the per-frequency state with `realizations` new spectra, in order.
struct AccumulatePush {
  uint count;         // number of spectra already accumulated
  uint elements;      // frequencies per spectrum (rows × cols)
  uint realizations;  // spectra in this batch
};

// NUFFT path (host/spectrum/nufft_gpu.cpp, docs/nufft.md). Spreading: one invocation per point adds its w×w
// kernel values, as int64 fixed point (value·2^scaleBits), onto the realization's nf×nf fine grid with integer
// atomics: integer addition is associative, so the grid does not depend on the order the points arrive in.
SS_CONST uint kNufftGroup = 64u;
SS_CONST uint kNufftMaxWidth = 16u;   // kernel width w (FINUFFT's cap)
SS_CONST uint kNufftMaxDegree = 24u;  // degree of the kernel's piecewise polynomial
SS_CONST uint kNufftCoefficients = kNufftMaxWidth * (kNufftMaxDegree + 1u);  // a multiple of 4 (std140 vec4s)

// Kernel piece j (cell i1 + j, j < width) at offset s ∈ [0, 1) of the point from cell i1 = ceil(t − w/2):
// Σₘ coef[j·(degree + 1) + m]·(2s − 1)^m, Horner from m = degree.
// A fine grid over the storage-buffer range is spread band by band: only the cells of rows [row0, row0 + rows),
// stored from row 0 of the band's grid.
// The width and degree are the shader's specialization constants 1 and 2; the coefficients are a uniform buffer of
// kNufftCoefficients.
struct NufftSpreadPush {
  uint n;     // points per realization (stride of the points buffer)
  uint fine;  // nf
  uint realizations;
  int scaleBits;
  uint row0;  // the band's first fine-grid row
  uint rows;  // rows of the band (all: nf)
};

// The points sorted by tile before the spreading (nufft_bin.comp): 2^tileBits × 2^tileBits tiles of the unit
// square per realization, about kNufftTileCells fine cells wide, and at most 2^14 tiles: one invocation scans a
// realization's tiles, and lavapipe ends an invocation's loops after 65 535 iterations in all (docs/render.md).
SS_CONST uint kNufftTileCells = 32u;
SS_CONST uint kNufftMaxTileBits = 7u;
struct NufftBinPush {
  uint n;  // points per realization
  uint realizations;
  uint tileBits;
};

// Convert, crop and deconvolve run one row per workgroup row: workgroup (x, y, z) covers kNufftGroup elements from
// x·kNufftGroup of row y (of the band: gl_NumWorkGroups.y rows) of realization z, so no lane divides by a
// run-time size (llvmpipe divides lane by lane).
// Fixed-point grid → the real fine grid the FFT's first pass (real to complex along x) reads, rows padded to
// nf + 2 reals for its nf/2 + 1 complex outputs; zeroes the fixed-point grid for the next batch.
struct NufftConvertPush {
  uint fine;  // nf
  int scaleBits;
};

// The FFT's rows (nf/2 + 1 complex each, ωx ∈ [0, nf/2]) → the columns ωx ∈ [0, K/2] the deconvolution needs,
// `pitch` ≥ K/2 + 1 per row (zeros after ωx = K/2): the FFT's second pass (along y) transforms only those
// (host/spectrum/nufft_fft.cpp). Row y of realization z of a band lands in row z·nf + row0 + y of the columns'
// storage segment.
struct NufftCropPush {
  uint fine;  // nf
  uint halfK;
  uint pitch;
  uint row0;
};

// S[r][row][c] = F[r][ωy mod nf][ωx] · corr[|ωx|] · corr[|ωy|] for ωy = row − K/2 ∈ [−K/2, 0],
// ωx = c − K/2 ∈ [−K/2, K/2], from the cropped columns ωx ∈ [0, K/2] (F of a real grid: F(−ωx, ωy) is
// conj F(ωx, −ωy)); corr[0 … K/2] = 1/(N·φ̂(ω)) for x, corr[K/2 + 1 …] = 1/φ̂(ω) for y, from the host (fp64, or
// rounded to fp32). Output rows from row0 (a band of the grid, as OuterProductPush); the columns lie in up to
// kNufftSegments storage buffers of `segmentRows` rows each (VkFFT's multi-buffer layout).
SS_CONST uint kNufftSegments = 4u;
struct NufftDeconvolvePush {
  uint fine;
  uint halfK;  // K/2
  uint pitch;  // complex values per row of the columns (NufftCropPush)
  uint row0;
  uint segmentRows;
};

// bench/fma_peak.comp: flops per invocation = 64 · iterations.
struct PeakPush {
  uint iterations;
};

// Spatial measures (shaders/measures/pairs.comp): one pass over the pairs i < j of one realization, in blocks.
// A dispatch covers the rows i ∈ [i0, i0 + rows) against the columns j ∈ [j0, j0 + cols), j > i only; every row
// carries its running sums from one dispatch to the next, in column order, so the sums are one left-to-right
// (compensated) sum per row whatever the blocking.
SS_CONST uint kMeasureGroup = 64u;     // rows per workgroup
SS_CONST uint kMeasureTile = 256u;     // columns per shared-memory tile
SS_CONST uint kMeasureCols = 1024u;    // columns per dispatch (a multiple of kMeasureTile)
SS_CONST uint kMeasureMaxBins = 512u;  // pcf bins: shared histogram + edge table + tile stay within 16 KiB
SS_CONST uint kDiscrepancyKinds = 5u;  // l2star, centered, wraparound, symmetric, generalized
// Bits of the `measures` specialization constant: which parts of the pass are compiled in.
SS_CONST uint kMeasurePcf = 1u;
SS_CONST uint kMeasureDiscrepancy = 2u;
SS_CONST uint kMeasureMinDistance = 4u;

struct MeasurePush {
  uint n;     // points in the realization
  uint i0;    // first row of the block (row state index 0)
  uint rows;  // rows in the block
  uint j0;    // first column of this dispatch
  uint cols;  // columns in this dispatch
  uint bins;  // pair-correlation bins over r ∈ [0, ½)
};

#ifdef __cplusplus
// The C++ layout is the GLSL one: a struct of `words` 32-bit scalars whose size is 4·words and whose last member
// is at 4·(words − 1) has no padding, so every member sits at 4·(its index), as in std430 and push constants. A
// push-constant block also fits the 128 bytes every Vulkan device provides.
#define SS_ASSERT_LAYOUT(type, words, last) \
  static_assert(sizeof(type) == 4 * (words) && offsetof(type, last) == 4 * ((words)-1), #type ": not the GLSL layout")
#define SS_ASSERT_PUSH(type, words, last) \
  SS_ASSERT_LAYOUT(type, words, last);    \
  static_assert(sizeof(type) <= 128, #type ": larger than the guaranteed push-constant range")
SS_ASSERT_PUSH(SamplerPush, 10, flags);
SS_ASSERT_PUSH(PhasorPush, 7, realizations);
SS_ASSERT_PUSH(OuterProductPush, 8, row0);
SS_ASSERT_PUSH(AccumulatePush, 3, realizations);
SS_ASSERT_PUSH(NufftSpreadPush, 6, rows);
SS_ASSERT_PUSH(NufftBinPush, 3, tileBits);
SS_ASSERT_PUSH(NufftConvertPush, 2, scaleBits);
SS_ASSERT_PUSH(NufftCropPush, 4, row0);
SS_ASSERT_PUSH(NufftDeconvolvePush, 5, segmentRows);
SS_ASSERT_PUSH(PeakPush, 1, iterations);
SS_ASSERT_PUSH(MeasurePush, 6, bins);
}  // namespace stochspec::gpu
#endif
#endif
