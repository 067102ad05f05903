#include "spectrum/stats.h"

#include <cmath>
#include <limits>
#include <string>

#include "common/error.h"
#include "common/welford.h"

namespace stochspec {

void Welford::add(double re, double im) {
  count += 1;
  welfordAdd(meanRe, m2Re, re, count);
  welfordAdd(meanIm, m2Im, im, count);
}

SpectrumStats finalize(int k, int n, const std::vector<Welford>& states) {
  const std::size_t cells = std::size_t(k) * std::size_t(k);
  if (k <= 0 || states.size() != cells)
    throw Error(Exit::internal, "finalize: " + std::to_string(states.size()) + " states for K = " + std::to_string(k));
  SpectrumStats s;
  s.k = k;
  s.n = n;
  s.realizations = int(states.front().count);
  for (auto* channel : {&s.meanRe, &s.meanIm, &s.amplitude, &s.periodogram, &s.variance}) channel->assign(cells, 0.0);
  const double nd = n;
  for (std::size_t i = 0; i < cells; ++i) {
    const Welford& w = states[i];
    if (w.count <= 0) continue;  // nothing accumulated: leave the zeros
    const double m2 = w.m2Re + w.m2Im;
    s.meanRe[i] = w.meanRe;
    s.meanIm[i] = w.meanIm;
    s.amplitude[i] = std::hypot(w.meanRe, w.meanIm);
    s.variance[i] =
        w.count < 2 ? std::numeric_limits<double>::quiet_NaN() : nd * m2 / (w.count - 1);  // undefined for M = 1
    // ⟨|S|²⟩ = |⟨S⟩|² + population variance: an exact identity, and a sum of non-negative terms.
    s.periodogram[i] = nd * (w.meanRe * w.meanRe + w.meanIm * w.meanIm + m2 / w.count);
  }
  return s;
}

const char* ringBinningName(RingBinning rings) { return rings == RingBinning::psa ? "psa" : "centred"; }

RingBinning parseRingBinning(const std::string& name) {
  if (name == "centred" || name == "centered") return RingBinning::centred;
  if (name == "psa") return RingBinning::psa;
  throw Error(Exit::usage, "--rings takes centred or psa, not '" + name + "'");
}

const char* ringBinningComment(RingBinning rings) {
  return rings == RingBinning::psa
             ? "radius r holds |w| in [r, r + 1) (PSA's rings)"
             : "radius r holds |w| in [r - 1/2, r + 1/2) (centred; --rings psa gives PSA's [r, r + 1))";
}

std::vector<RadialRow> radialAverage(const SpectrumStats& stats, RingBinning rings) {
  const int half = stats.k / 2;
  const std::size_t cells = std::size_t(stats.k) * std::size_t(stats.k);
  for (const auto* channel : {&stats.periodogram, &stats.amplitude, &stats.variance})
    if (channel->size() != cells) throw Error(Exit::internal, "radialAverage: channel size does not match K");
  std::vector<RadialRow> rows(static_cast<std::size_t>(half));
  // Welford for the periodogram over each ring: one pass, and a flat ring gives a spread of exactly 0.
  std::vector<Welford> spread(rows.size());
  for (int wy = -half; wy < half; ++wy)
    for (int wx = -half; wx < half; ++wx) {
      // |ω|² is an integer and (r + ½)² is not, so no |ω| sits on a centred ring's boundary and lround cannot tie;
      // the square root of a perfect square is exact, so PSA's floor is exact too.
      const double radius = std::sqrt(double(wx * wx + wy * wy));
      const long r = rings == RingBinning::psa ? long(std::floor(radius)) : std::lround(radius);
      if (r >= half) continue;
      const std::size_t i = stats.index(wx, wy);
      RadialRow& row = rows[std::size_t(r)];
      row.count += 1;
      row.amplitude += stats.amplitude[i];
      row.variance += stats.variance[i];
      spread[std::size_t(r)].add(stats.periodogram[i], 0.0);
    }
  for (std::size_t r = 0; r < rows.size(); ++r) {
    RadialRow& row = rows[r];
    const Welford& p = spread[r];
    row.radius = int(r);
    row.amplitude /= double(row.count);
    row.variance /= double(row.count);
    row.periodogram = p.meanRe;
    const double mean2 = p.meanRe * p.meanRe;
    if (row.count < 2)  // ring 0 holds DC alone: no spread to measure
      row.anisotropyDb = std::numeric_limits<double>::quiet_NaN();
    else if (p.m2Re == 0.0 || mean2 == 0.0)  // documented floor for a perfectly flat ring: no -inf in the CSV
      row.anisotropyDb = -300.0;
    else
      row.anisotropyDb = 10.0 * std::log10(p.m2Re / (p.count - 1) / mean2);
  }
  return rows;
}

}  // namespace stochspec
