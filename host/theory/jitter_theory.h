// Closed forms for jittered k×k grids (N = k²) on the unit torus: the exact expected spectrum and variance of
// the spectrum, and Subr & Kautz's second-order forms (eq 8–11) with where they stop holding.
//
// Conventions (the suite's and the paper's, checked against its §3 and Appendices A, B):
// - σ in sampler keys is a fraction of the grid spacing 1/k; the offset's actual scale is s = σ/k (the paper's
//   "reported σ divided by √N"). The paper's σ inside eq 8–11 is this actual scale s.
// - Gaussian: each axis N(0, s²) independently (the paper's radially symmetric Normal of variance s² per axis).
//   Box: each axis uniform in [−s, s] (the paper's "rectangular distribution in [−σ, σ]"; its std is s/√3).
// - The paper's ω is 1D. In 2D its forms hold with ω → |ω| to second order for both offsets, since
//   φ(ω) = 1 − (2π)²·E[(ω·ψ)²]/2 + O(|ω|⁴) and E[(ω·ψ)²] = |ω|²·E[ψx²] for iid axes. So everywhere below
//   x = 2π·s·|ω|, and the paper's forms read: eq 8 1 − x²/2, eq 9 x²(1 + x²/2), eq 10 1 − x²/6,
//   eq 11 x²(1/3 + x²/45) (eq 9's (2πωσ)²(1 + 2(πωσ)²) and eq 11's (2πωσ)²(1/3 + 4(πωσ)²/45) rewritten).
//   eq 9 and 11 are N·V, the normalization of the `variance` channel.
// - Beyond second order the exact forms differ from the paper's quartic terms: 1 − exp(−x²) = x² − x⁴/2 + …
//   against eq 9's x² + x⁴/2, and 1 − sinc²(x) = x²/3 − 2x⁴/45 + … against eq 11's x²/3 + x⁴/45 (the paper
//   truncates the Taylor series of the phasor in ψ before taking the variance, which drops the ψ·ψ³ cross terms).
#pragma once

#include <complex>
#include <optional>
#include <string>
#include <vector>

#include "io/spectrum_files.h"
#include "samplers/sampler_key.h"
#include "spectrum/stats.h"

namespace stochspec {

// disc: uniform in the disc of radius s (bjitter.radial), φ = 2J₁(2πs|ω|)/(2πs|ω|); no paper form.
enum class Offset { none, gaussian, box, disc };

// A k×k grid of cell centres c = ((i + ½)/k, (l + ½)/k), moved per realization by one common shift uniform in
// [shiftLow, shiftLow + β)/k per axis, then each sample moved by an independent offset of scale s = σ/k.
struct JitterModel {
  int k = 0;
  Offset offset = Offset::none;
  double sigma = 0;     // offset scale as a fraction of the spacing
  double beta = 0;      // common shift width as a fraction of the spacing (0: none)
  double shiftLow = 0;  // common shift start as a fraction of the spacing
};

// The centred grid's spectrum: S(ω) = (1/N) Σ exp(−2πi ω·c) = (−1)^{(ωx + ωy)/k} where ω ≡ 0 (mod k), else 0
// (each axis sums to k·exp(−πi ωx/k) on the aliases; the half-cell centring gives the sign).
std::complex<double> gridSpectrum(int k, int wx, int wy);

// φ(ω) = E[exp(−2πi ω·ψ)] of the per-sample offset (real: the offsets are symmetric), and 1 − φ² without
// cancellation (hard case 6: expm1 for the Gaussian, a series for 1 − sinc at small arguments).
double offsetCharacteristic(Offset offset, double scale, double wx, double wy);
double offsetOneMinusSquare(Offset offset, double scale, double wx, double wy);

// Exact ⟨S(ω)⟩ = S_grid(ω)·φ_shift(ω)·φ(ω), and N·V(S(ω)) = (1 − φ²) + N·φ²·|S_grid|²·(1 − |φ_shift|²): the
// first term from the N independent offsets, the second from the shift, common to all samples, that rotates the
// whole spectrum by one random phase (it moves variance from nowhere but the aliases).
std::complex<double> expectedSpectrum(const JitterModel& model, int wx, int wy);
double varianceN(const JitterModel& model, int wx, int wy);

// The exact expected statistics on a K×K frequency grid, in the `SpectrumStats` layout: mean = ⟨S⟩, amplitude =
// |⟨S⟩|, periodogram = N·⟨|S|²⟩, variance = N·V(S); realizations = 0 (an expectation, not a measurement).
SpectrumStats expectedStats(const JitterModel& model, int k);

// The model of a sampler key, where an exact form exists: grid, ujitter, jitter (box with σ = ½), gjitter and
// bjitter in every reading of σ (`.n`, `.unit`, `.radial`: a disc for bjitter), ugjitter; nothing for the others (not a
// jittered grid, or no closed form on the torus: `.clamp`, rotgrid, poisson, …).
std::optional<JitterModel> jitterModel(const SamplerSpec& spec, int n);

// ⟨S(ω)⟩ and N·V(S(ω)) of gjitter or bjitter with the clamped border (`.clamp`), where the torus forms do not
// hold: per axis, E exp(−2πiωX) of the clamped coordinate X = clamp(c + ψ, 0, 1) is the border masses plus a
// Gauss–Legendre integral over the offset's density; ⟨S⟩ = Ax·Ay with A the mean over the k cells, and
// N·V = 1 − Bx·By with B the mean of |E exp(−2πiωX)|² (independent samples and axes). Also exact for the wrapped
// key where no sample can leave the square. Throws Error(Exit::usage) for other keys (bjitter.radial's disc does not
// split into axes) or n ≠ k².
struct SpectrumMoments {
  std::complex<double> mean;
  double varianceN = 0;
};
SpectrumMoments clampedMoments(const SamplerSpec& spec, int n, int wx, int wy);

// Extra columns for a radial CSV: theory_amplitude and theory_variance, the ring means of the exact |⟨S⟩| and
// N·V over the same frequencies as radialAverage, for the jitter families with a parameter (gjitter, bjitter,
// ugjitter); empty for the others, whose CSV keeps its original columns.
std::vector<CsvColumn> radialTheoryColumns(const SamplerSpec& spec, int n, int k);

// ---- the paper's second-order forms against the exact ones, as functions of x = 2π·s·|ω| ----------------------

enum class Quantity { amplitude, variance };  // |⟨S'⟩| : |⟨S⟩| on the aliases; N·V

// Along the direction at angle `theta` from the ωx axis (the Gaussian is isotropic; the box is not).
double exactForm(Offset offset, Quantity quantity, double x, double theta);
// eq 8, 9 (gaussian), 10, 11 (box); throws Error(Exit::internal) for the disc, which the paper does not treat.
double paperForm(Offset offset, Quantity quantity, double x);
int paperEquation(Offset offset, Quantity quantity);

// The smallest x at which |paper − exact| > threshold·|exact| (found by a scan, then bisection to 1e-12).
double departureX(Offset offset, Quantity quantity, double theta, double threshold);

struct Departure {
  Offset offset;
  Quantity quantity;
  int equation;
  double theta;      // direction
  double threshold;  // relative departure
  double x;          // 2π·s·|ω| where it is first exceeded
};
// Gaussian, box along an axis (θ = 0, the paper's 1D setting) and along the diagonal (θ = π/4), for each
// threshold.
std::vector<Departure> departureTable(const std::vector<double>& thresholds);

const char* offsetName(Offset offset);
const char* quantityName(Quantity quantity);

}  // namespace stochspec
