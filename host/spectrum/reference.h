// fp64 CPU twin of the spectrum stage, from the definition S(ω) = (1/N) Σ_j exp(−2πi ω·x_j).
#pragma once

#include <complex>
#include <vector>

#include "samplers/point_set.h"
#include "spectrum/stats.h"

namespace stochspec {

// exp(−2πi ω u·2⁻³²) with the phase reduced exactly in integers first.
std::complex<double> referencePhasor(int w, std::uint32_t u);

// S over the whole K×K grid for realization r (separable: per-sample 1D tables, then an outer-product sum).
std::vector<std::complex<double>> referenceSpectrum(const PointSet& points, int r, int k);

// S at one frequency by the direct sum.
std::complex<double> directSpectrum(const PointSet& points, int r, int wx, int wy);

// The three statistics over all realizations (Welford in realization order, as on the GPU).
SpectrumStats referenceStats(const PointSet& points, int k);

}  // namespace stochspec
