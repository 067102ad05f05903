// Bias and variance predicted from sampling spectra (the paper's eq 3–5) for band-limited trigonometric
// integrands f = c0 + Σ a cos 2πω·x + b sin 2πω·x, whose spectrum is f̂(±ω) = (a ∓ ib)/2 on 2T frequencies.
// Sign: we write the error of an estimate as F − I = Σ_{ω≠0} f̂(−ω)·S(ω) (the paper's Δ = I − F).
#pragma once

#include <complex>
#include <vector>

#include "integrate/integrands.h"
#include "samplers/point_set.h"

namespace stochspec {

struct SpectralTerm {
  int wx, wy;
  std::complex<double> fHatMinus;  // f̂(−ω)
};

// The 2T frequencies ±ω of a trig integrand with f̂(−ω).
std::vector<SpectralTerm> trigSpectrum(const Integrand& f);

// Eq 3 for realization r: Σ f̂(−ω)·S(ω) over ±ω with S from the fp64 direct sum (spectrum/reference.h). The
// imaginary part is round-off (Hermitian pairs); returned whole so callers can check it.
std::complex<double> spectralError(const std::vector<SpectralTerm>& terms, const PointSet& points, int r);

struct SpectralPrediction {
  double bias = 0, biasSe = 0;  // eq 4 with ⟨S⟩ over the spectrum's realizations, and its standard error
  double varianceEq5 = 0;       // eq 5: Σ V(S(ω))·|f̂(−ω)|², V = V(Re) + V(Im), unbiased
  double varianceExact = 0;  // Σ_ω Σ_ω' f̂(−ω) conj f̂(−ω') Cov(S(ω), S(ω')): eq 5 plus every cross-covariance
};

// S_r(ω) of every term for each realization r of `points`, at [r·terms.size() + t] (fp64 direct sums): what a
// prediction needs of a realization, so that it splits by realization (shards, docs/shards.md).
std::vector<std::complex<double>> spectraAtTerms(const std::vector<SpectralTerm>& terms, const PointSet& points);

// Predictions from the spectra (spectraAtTerms's layout) of m realizations independent of the ones integrated.
SpectralPrediction predictFromSpectra(const std::vector<SpectralTerm>& terms,
                                      const std::vector<std::complex<double>>& spectra, int m);
// The same from the realizations of `points`.
SpectralPrediction predictFromSpectra(const std::vector<SpectralTerm>& terms, const PointSet& points);

}  // namespace stochspec
