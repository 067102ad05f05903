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

// The kernel and grids for one tolerance ε and grid K, as FINUFFT chooses them for upsampling σ = 2 but one
// cell wider: FINUFFT's w = ⌈log10(1/ε)⌉ + 1 is accurate to about ε in the relative ℓ2 norm, and on sets with
// |S| = 1 everywhere (one spot, a grid's aliases) its largest error over the grid reached 15ε (fp64, ε = 1e-9,
// tests/test_nufft.cpp), over the 10ε this path promises. So w = ⌈log10(1/ε)⌉ + 2 (at most 16), β = 2.30·w,
// fine grid nf = 2K (at least 2w).
int nufftWidth(double tolerance);
struct NufftPlan {
  double tolerance = 1e-6;
  bool fp64 = false;  // kernel, fine grid and FFT in fp64 (else fp32)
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

// Tolerances the modes are tested at (docs/nufft.md): fp32 down to 1e-6, fp64 down to 1e-12.
inline constexpr double kNufftMinTolerance32 = 1e-6, kNufftMinTolerance64 = 1e-12;

// Throws Error(Exit::usage) for a tolerance outside [min, 0.1] of the precision, or a grid that is not even.
NufftPlan makeNufftPlan(double tolerance, int k, int n, bool fp64);

// φ(z) = exp(β(√(1 − z²) − 1)) for |z| ≤ 1, else 0.
double esKernel(double z, double beta);
// ∫ φ(2s/w) cos(2π ω s / nf) ds over s ∈ [−w/2, w/2] (fine-grid cells), by Gauss–Legendre quadrature in fp64.
double esKernelFourier(double omega, int width, double beta, int fine);

// The device's spreading, bit for bit (nufft_spread.comp): the fixed-point fine grid, nf² cells per
// realization, of `n` points given as 32-bit fixed-point pairs (x, y).
std::vector<std::int64_t> spreadCpu(const NufftPlan& plan, const std::uint32_t* xy, int n);

// S(ω) = (1/N) Σ exp(−2πi ω·x) by the NUFFT entirely in fp64 on the host (spreadCpu, a direct DFT of the fine
// grid, the deconvolution), in the direct path's layout: ωy ∈ [−K/2, 0] × ωx ∈ [−K/2, K/2], (re, im) pairs.
// For tests at small K.
std::vector<double> nufftSpectrumCpu(const NufftPlan& plan, const std::uint32_t* xy, int n);

// auto: the cheaper of the two by `model` (cost_model.h; `precision` is the mode's name): direct a·N·(K/2 + 1)²,
// NUFFT b·nf² log2(nf²) + c·nf² + d·N·w². `why` states both estimates and the model's source.
struct MethodChoice {
  Method method = Method::direct;
  std::string why;
};
MethodChoice chooseMethod(Method asked, int n, int k, double tolerance, const std::string& precision,
                          const CostModel& model);

}  // namespace stochspec
