// Gauss–Legendre quadrature (fp64): reference integrals (Fresnel), the NUFFT kernel's Fourier transform and
// brute-force checks in tests.
#pragma once

#include <cmath>
#include <numbers>
#include <vector>

namespace stochspec {

// Gauss–Legendre nodes x and weights w of order n on [−1, 1] (Newton iteration on the Legendre recurrence, to
// round-off).
inline void gaussLegendreRule(int n, std::vector<double>& x, std::vector<double>& w) {
  x.assign(std::size_t(n), 0), w.assign(std::size_t(n), 0);
  for (int i = 0; i < n; ++i) {
    double z = std::cos(std::numbers::pi * (i + 0.75) / (n + 0.5)), dp = 0;
    for (int it = 0; it < 100; ++it) {
      double p0 = 1, p1 = z;
      for (int m = 2; m <= n; ++m) {
        const double p2 = ((2 * m - 1) * z * p1 - (m - 1) * p0) / m;
        p0 = p1, p1 = p2;
      }
      dp = n * (z * p1 - p0) / (z * z - 1);
      const double step = p1 / dp;
      z -= step;
      if (std::abs(step) < 1e-16) break;
    }
    x[std::size_t(i)] = z, w[std::size_t(i)] = 2 / ((1 - z * z) * dp * dp);
  }
}

inline constexpr int kGaussOrder = 10;

// The order-kGaussOrder rule of the composite quadrature below.
struct GaussLegendre {
  std::vector<double> x, w;
  GaussLegendre() { gaussLegendreRule(kGaussOrder, x, w); }
};

inline const GaussLegendre& gaussLegendre() {
  static const GaussLegendre rule;
  return rule;
}

// ∫_lo^hi f over `panels` equal panels.
template <class F>
auto integrate1d(F f, double lo, double hi, int panels) {
  const GaussLegendre& g = gaussLegendre();
  const double h = (hi - lo) / panels;
  decltype(f(lo)) sum{};
  for (int p = 0; p < panels; ++p)
    for (int i = 0; i < kGaussOrder; ++i) sum += g.w[i] * 0.5 * h * f(lo + h * (p + 0.5 * (1 + g.x[i])));
  return sum;
}

// ∫∫ f over the unit square on panels × panels tensor-product cells.
template <class F>
double integrateSquare(F f, int panels) {
  return integrate1d([&](double y) { return integrate1d([&](double x) { return f(x, y); }, 0.0, 1.0, panels); }, 0.0,
                     1.0, panels);
}

}  // namespace stochspec
