#include "integrate/predict.h"

#include <cmath>

#include "spectrum/reference.h"

namespace stochspec {

std::vector<SpectralTerm> trigSpectrum(const Integrand& f) {
  std::vector<SpectralTerm> terms;
  for (const TrigTerm& t : f.terms) {
    terms.push_back({t.wx, t.wy, {t.a / 2, t.b / 2}});     // f̂(−ω) = (a + ib)/2
    terms.push_back({-t.wx, -t.wy, {t.a / 2, -t.b / 2}});  // f̂(ω) = (a − ib)/2 at −ω
  }
  return terms;
}

std::complex<double> spectralError(const std::vector<SpectralTerm>& terms, const PointSet& points, int r) {
  std::complex<double> sum = 0;
  for (const SpectralTerm& t : terms) sum += t.fHatMinus * directSpectrum(points, r, t.wx, t.wy);
  return sum;
}

std::vector<std::complex<double>> spectraAtTerms(const std::vector<SpectralTerm>& terms, const PointSet& points) {
  std::vector<std::complex<double>> s(terms.size() * std::size_t(points.realizations));
  for (int r = 0; r < points.realizations; ++r)
    for (std::size_t t = 0; t < terms.size(); ++t)
      s[std::size_t(r) * terms.size() + t] = directSpectrum(points, r, terms[t].wx, terms[t].wy);
  return s;
}

SpectralPrediction predictFromSpectra(const std::vector<SpectralTerm>& terms, const PointSet& points) {
  return predictFromSpectra(terms, spectraAtTerms(terms, points), points.realizations);
}

SpectralPrediction predictFromSpectra(const std::vector<SpectralTerm>& terms,
                                      const std::vector<std::complex<double>>& s, int m) {
  const std::size_t k = terms.size();
  std::vector<std::complex<double>> mean(k);
  for (int r = 0; r < m; ++r)
    for (std::size_t t = 0; t < k; ++t) mean[t] += s[std::size_t(r) * k + t] / double(m);
  SpectralPrediction p;
  for (std::size_t t = 0; t < k; ++t) p.bias += (terms[t].fHatMinus * mean[t]).real();
  // Complex covariance C(ω, ω') = Σ_r (S_r(ω) − ⟨S(ω)⟩)(S_r(ω') − ⟨S(ω')⟩)* / (M − 1).
  for (std::size_t a = 0; a < k; ++a)
    for (std::size_t b = 0; b < k; ++b) {
      std::complex<double> c = 0;
      for (int r = 0; r < m; ++r)
        c += (s[std::size_t(r) * k + a] - mean[a]) * std::conj(s[std::size_t(r) * k + b] - mean[b]);
      c /= double(m - 1);
      const std::complex<double> q = terms[a].fHatMinus * std::conj(terms[b].fHatMinus) * c;
      p.varianceExact += q.real();
      if (a == b) p.varianceEq5 += q.real();
    }
  p.biasSe = std::sqrt(std::max(p.varianceExact, 0.0) / m);
  return p;
}

}  // namespace stochspec
