// The NUFFT path's numerics on the host (docs/nufft.md): the exponential-of-semicircle kernel, its width and
// shape from the tolerance, its piecewise-polynomial form the device evaluates, its Fourier transform for the
// deconvolution (fp64 quadrature), and the CPU twin of the spreading.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "spectrum/cost_model.h"

namespace stochspec {

// How the spectrum is computed: the direct sum O(N·K²), or a type-1 NUFFT O(nf² log nf + N·w²); auto picks by
// the cost model of chooseMethod.
enum class Method { direct, nufft, automatic };
const char* methodName(Method m);
Method parseMethod(const std::string& name);  // throws Error(Exit::usage)

// The fine grid's upsampling σ ≈ nf/K: 2 (nf = 2K), or 1.25 (a grid of 0.39× the cells for a wider kernel, as
// FINUFFT uses where the FFT dominates); auto: the cheaper by the cost model (chooseUpsampling).
enum class Upsampling { automatic, two, fiveFourths };
const char* upsamplingName(Upsampling u);             // "auto", "2", "1.25"
Upsampling parseUpsampling(const std::string& name);  // throws Error(Exit::usage)

// The kernel width w for ε at σ, 0 where σ does not reach ε within kNufftMaxWidth (shaders/common/shared.h).
// σ = 2: FINUFFT's w = ⌈log10(1/ε)⌉ + 1 is accurate to about ε in the relative ℓ2 norm. On sets with |S| = 1
// everywhere (one spot, a grid's aliases) its largest error over the grid stays within 0.72 of the 10ε this path
// promises from ε = 0.1 down to 1e-6 (fp32 and fp64, tests/test_nufft.cpp; one point at 24 × 24 offsets within a
// cell, the CPU twin: 0.75, tests/test_nufft_unit.cpp), but reached 15ε at 1e-9 and 11–14ε at 1e-12 (fp64): so
// below 1e-6 one cell more, w = ⌈log10(1/ε)⌉ + 2. σ = 1.25:
// FINUFFT's w = ⌈ln(1/ε)/(π√(1 − 1/σ))⌉ plus the cells the same tests need (docs/nufft.md).
int nufftWidth(double tolerance, Upsampling sigma);
// The kernel's shape β: FINUFFT's 2.30·w at σ = 2, γ·π·(1 − 1/(2σ))·w with γ = 0.97 at σ = 1.25.
double nufftBeta(int width, Upsampling sigma);
// The fine grid nf: 2K at σ = 2; at σ = 1.25 the smallest even 7-smooth integer ≥ 1.25·K (VkFFT plans a prime
// factor above 13 by Bluestein, see nufft_fft.cpp); both at least 2w.
int nufftFineGrid(int k, int width, Upsampling sigma);

struct NufftPlan {
  double tolerance = 1e-6;
  bool fp64 = false;                        // kernel, fine grid and FFT in fp64 (else fp32)
  Upsampling upsampling = Upsampling::two;  // σ as chosen (never automatic)
  std::string upsamplingWhy;                // asked for, or the cost model's estimates
  std::string arithmeticWhy;                // chooseNufftArithmetic's (set by the caller)
  int k = 0, fine = 0, width = 0, degree = 0;
  double beta = 0;
  int scaleBits = 0;               // the fixed-point grid holds value·2^scaleBits (int64)
  std::vector<double> coef;        // width × (degree + 1): piece j in x = 2s − 1, lowest power first
  std::vector<double> correction;  // 1/(N·φ̂(ω)), ω = 0 … K/2 (both axes)
};

// How one batch's fine grids are laid out in storage buffers. A grid within the device's storage-buffer range is
// one band of nf rows in one column segment. A larger one (K = 4096: an 8192² int64 grid is 512 MiB, lavapipe's
// range is 128 MiB) is spread, converted and transformed along x band by band of `bandRows` rows through the same
// buffers, and its columns lie in `segments` buffers of equal size; the batch is then one realization.
struct NufftLayout {
  int bandRows = 0;  // a divisor of nf; nf: no bands
  int segments = 1;  // ≤ gpu::kNufftSegments
};

// Tolerances the modes are tested at (docs/nufft.md): fp32 down to 1e-6, fp64 down to 1e-12. σ = 1.25 in fp32
// stops at 1e-4: the deconvolution divides the corner frequencies by φ̂(K/2)², 6.4·10⁴ times smaller than φ̂(0)²
// at ε = 1e-6 (7.6 at σ = 2), which magnifies the fp32 roundings of the kernel, grid and FFT past 10ε below it.
inline constexpr double kNufftMinTolerance32 = 1e-6, kNufftMinTolerance64 = 1e-12, kNufftMinTolerance125x32 = 1e-4;

// Whether σ reaches ε in that precision (a tolerance the precision allows is assumed): σ = 2 always; σ = 1.25 in
// fp32 down to kNufftMinTolerance125x32, in fp64 while its width fits kNufftMaxWidth.
bool upsamplingReaches(Upsampling sigma, double tolerance, bool fp64);

// σ for N points on grid K at ε: `asked`, or with automatic the cheaper of those that reach ε by `model`
// (nufftCostMs; a tie keeps 2). Throws Error(Exit::usage) for a σ asked for that does not reach ε.
struct UpsamplingChoice {
  Upsampling upsampling = Upsampling::two;
  std::string why;
};
UpsamplingChoice chooseUpsampling(Upsampling asked, double tolerance, int k, int n, bool fp64, const CostModel& model);

// The NUFFT's arithmetic for a precision mode (its name): fp64 in fp64, fp32 in exact32. exact32-acc64 keeps fp64
// spectra and statistics, so its NUFFT runs in fp64 where `model` finds that cheaper (each arithmetic at its
// cheaper σ): σ = 1.25 reaches ε = 1e-6 only in fp64, on a grid of 0.39 times the cells. Throws Error(Exit::usage)
// when no arithmetic allowed reaches ε at the σ asked for.
struct ArithmeticChoice {
  bool fp64 = false;
  std::string why;
};
ArithmeticChoice chooseNufftArithmetic(const std::string& precision, Upsampling asked, double tolerance, int k, int n,
                                       const CostModel& model);

// Throws Error(Exit::usage) for a tolerance outside [min, 0.1] of the precision, a grid that is not even, or a
// σ that does not reach the tolerance.
NufftPlan makeNufftPlan(double tolerance, int k, int n, bool fp64, Upsampling upsampling = Upsampling::automatic,
                        const CostModel& model = builtinCostModel());

// φ(z) = exp(β(√(1 − z²) − 1)) for |z| ≤ 1, else 0.
double esKernel(double z, double beta);
// ∫ φ(2s/w) cos(2π ω s / nf) ds over s ∈ [−w/2, w/2] (fine-grid cells), by Gauss–Legendre quadrature in fp64.
double esKernelFourier(double omega, int width, double beta, int fine);

// The device's spreading, bit for bit (nufft_spread.comp): the fixed-point fine grid, nf² cells per
// realization, of `n` points given as 32-bit fixed-point pairs (x, y).
std::vector<std::int64_t> spreadCpu(const NufftPlan& plan, const std::uint32_t* xy, int n);

// The spreading's order (nufft_bin.comp): each realization's points sorted by tile, 2^bits × 2^bits tiles of the
// unit square about kNufftTileCells fine cells wide (at least 2 × 2, at most 2^7 × 2^7). nufftTile is a point's
// tile, row-major.
int nufftTileBits(int fine);
std::uint32_t nufftTile(std::uint32_t x, std::uint32_t y, int bits);

// S(ω) = (1/N) Σ exp(−2πi ω·x) by the NUFFT entirely in fp64 on the host (spreadCpu, a direct DFT of the fine
// grid, the deconvolution), in the direct path's layout: ωy ∈ [−K/2, 0] × ωx ∈ [−K/2, K/2], (re, im) pairs.
// For tests at small K.
std::vector<double> nufftSpectrumCpu(const NufftPlan& plan, const std::uint32_t* xy, int n);

// auto: the cheaper of the two by `model` (cost_model.h; `precision` is the mode's name): direct a·N·(K/2 + 1)²,
// NUFFT b·nf² log2(nf²) + c·nf² + d·N·w² at the σ chooseUpsampling takes. `why` states both estimates, σ and the
// model's source.
struct MethodChoice {
  Method method = Method::direct;
  std::string why;
};
MethodChoice chooseMethod(Method asked, int n, int k, double tolerance, const std::string& precision,
                          const CostModel& model, Upsampling upsampling = Upsampling::automatic);

}  // namespace stochspec
