#include "integrate/convergence.h"

#include <algorithm>
#include <cmath>

namespace stochspec {

EstimateSummary summarizeEstimates(const std::vector<double>& estimates, int m, const std::vector<double>& references) {
  EstimateSummary s;
  const auto instances = double(references.size());
  double withinVariance = 0, relVarianceVariance = 0;
  for (std::size_t i = 0; i < references.size(); ++i) {
    const double* e = &estimates[i * std::size_t(m)];
    double mean = 0;
    for (int r = 0; r < m; ++r) mean += e[r] / m;
    double m2 = 0, m4 = 0;
    for (int r = 0; r < m; ++r) m2 += std::pow(e[r] - mean, 2), m4 += std::pow(e[r] - mean, 4) / m;
    const double variance = m > 1 ? m2 / (m - 1) : 0;
    s.relError += (mean / references[i] - 1) / instances;
    s.relVariance += variance / (mean * mean) / instances;
    s.meanError += (mean - references[i]) / instances;
    withinVariance += variance / instances;
    s.relErrorSe += variance / (references[i] * references[i]) / instances;
    // Var(s²) ≈ (μ₄ − σ⁴(M − 3)/(M − 1))/M: no normality assumed (binary integrands at small N are far from it).
    const double varianceOfVariance = m > 3 ? std::max(0.0, (m4 - variance * variance * (m - 3) / (m - 1)) / m) : 0;
    relVarianceVariance += varianceOfVariance / std::pow(mean, 4) / (instances * instances);
  }
  // Instances are independent, each mean has variance σᵢ²/m; the average of I of them σ̄²/(m·I).
  s.meanErrorSe = std::sqrt(withinVariance / (m * instances));
  s.relErrorSe = std::sqrt(s.relErrorSe / (m * instances));
  s.relVarianceLogSe = s.relVariance > 0 ? std::sqrt(relVarianceVariance) / s.relVariance : 0;
  return s;
}

SlopeFit fitLogLog(const std::vector<double>& x, const std::vector<double>& y, const std::vector<double>& logSe) {
  const std::size_t n = x.size();
  const bool weighted =
      logSe.size() == n && std::all_of(logSe.begin(), logSe.end(), [](double e) { return e > 0 && std::isfinite(e); });
  std::vector<double> w(n, 1.0);
  if (weighted)
    for (std::size_t i = 0; i < n; ++i) w[i] = 1 / (logSe[i] * logSe[i]);
  double sw = 0, mx = 0, my = 0;
  for (std::size_t i = 0; i < n; ++i) sw += w[i], mx += w[i] * std::log(x[i]), my += w[i] * std::log(y[i]);
  mx /= sw, my /= sw;
  double sxx = 0, sxy = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const double dx = std::log(x[i]) - mx;
    sxx += w[i] * dx * dx, sxy += w[i] * dx * (std::log(y[i]) - my);
  }
  SlopeFit f;
  f.slope = sxy / sxx;
  f.intercept = my - f.slope * mx;
  double chi2 = 0;
  for (std::size_t i = 0; i < n; ++i)
    chi2 += w[i] * std::pow(std::log(y[i]) - f.intercept - f.slope * std::log(x[i]), 2);
  const double dof = n > 2 ? double(n - 2) : 0;
  if (dof == 0) return f;
  f.slopeSe = weighted ? std::sqrt(std::max(1.0, chi2 / dof) / sxx) : std::sqrt(chi2 / dof / sxx);
  return f;
}

}  // namespace stochspec
