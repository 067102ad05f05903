// The paper's three spectral statistics on a K×K integer frequency grid.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace stochspec {

// Pixel (x, y) of a K×K image holds ω = (x − K/2, y − K/2); row-major, index y·K + x.
// Normalization: S(ω) = (1/N) Σ_j exp(−2πi ω·x_j), so S(0) = 1.
//   mean        = ⟨S⟩ (complex)              amplitude = |⟨S⟩|
//   periodogram = N·⟨|S|²⟩                  variance  = N·(V(Re S) + V(Im S)), unbiased (÷ M−1); NaN for M = 1
struct SpectrumStats {
  int k = 0;             // grid size (even)
  int n = 0;             // points per realization
  int realizations = 0;  // M
  std::vector<double> meanRe, meanIm, amplitude, periodogram, variance;

  std::size_t index(int wx, int wy) const { return std::size_t(wy + k / 2) * std::size_t(k) + std::size_t(wx + k / 2); }
};

// Running Welford state for one frequency (fp64). Merging batches uses Chan's formula.
struct Welford {
  double count = 0, meanRe = 0, meanIm = 0, m2Re = 0, m2Im = 0;
  void add(double re, double im);
};

// Finalizes per-frequency Welford states (size K·K, same indexing) into the statistics.
SpectrumStats finalize(int k, int n, const std::vector<Welford>& states);

// How frequencies fall into rings of integer radius r: centred |ω| ∈ [r − ½, r + ½) (the default: ring r's mean
// radius is r), or PSA's |ω| ∈ [r, r + 1) (`--rings psa`, to diff against PSA's output line by line).
enum class RingBinning { centred, psa };
const char* ringBinningName(RingBinning rings);
RingBinning parseRingBinning(const std::string& name);  // throws Error(Exit::usage)
const char* ringBinningComment(RingBinning rings);      // the CSV's "rings:" line

// One ring per integer radius r, up to the largest ring fully inside the grid (K/2 − 1).
// anisotropyDb follows PSA: 10·log10(variance of the periodogram over the ring / its mean²); NaN for ring 0,
// which holds DC alone.
struct RadialRow {
  int radius = 0;
  std::int64_t count = 0;
  double periodogram = 0, amplitude = 0, variance = 0, anisotropyDb = 0;
};
std::vector<RadialRow> radialAverage(const SpectrumStats& stats, RingBinning rings = RingBinning::centred);

}  // namespace stochspec
