// Integrands (CPU): exact point location in triangles, analytic references against brute-force quadrature, the
// spectral error identity (eq 3) and the bias prediction (eq 4), and the convergence statistics.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <numeric>

#include "common/quadrature.h"
#include "common/rng.h"
#include "integrate/convergence.h"
#include "integrate/gpu_integrate.h"
#include "integrate/integrands.h"
#include "integrate/predict.h"
#include "samplers/cpu_samplers.h"

namespace stochspec {
namespace {

SamplerRun makeRun(const std::string& key, int n, std::uint32_t seed) {
  SamplerRun run;
  run.spec = parseSamplerKey(key);
  run.n = n;
  run.seed = seed;
  return run;
}

int coverage(const Integrand& f, std::int64_t qx, std::int64_t qy) {
  int covered = 0;
  evaluateIntegrand(f, std::uint32_t(qx << 2), std::uint32_t(qy << 2), &covered);
  return covered;
}

TEST(Integrands, TriangulationTilesTheSquare) {
  for (std::uint32_t i = 0; i < 200; ++i) {
    const Integrand f = makeIntegrand(IntegrandFamily::constant, 7, i);
    EXPECT_EQ(f.triangles.size(), 2u * 8 + 2) << "instance " << i;  // 2·(8 + 4) − 2 − 4 for a square hull
  }
}

// Every point of the square lies in exactly one triangle: random points, every vertex, points on edges (exact
// integer points of each edge) and the square's left and bottom sides.
TEST(Integrands, PointLocationIsExact) {
  for (IntegrandFamily family : {IntegrandFamily::occlusion, IntegrandFamily::constant, IntegrandFamily::linear})
    for (std::uint32_t i = 0; i < 20; ++i) {
      const Integrand f = makeIntegrand(family, 3, i);
      for (std::uint32_t j = 0; j < 2000; ++j) {
        const auto w = randomWords(11, i, j, 0);
        int covered = 0;
        evaluateIntegrand(f, w[0], w[1], &covered);
        ASSERT_EQ(covered, 1) << integrandName(family) << " instance " << i;
      }
      const std::int64_t s = kVertexScale;
      for (std::int64_t t : {std::int64_t(0), s / 3, s / 2, s - 1}) {
        ASSERT_EQ(coverage(f, t, 0), 1);
        ASSERT_EQ(coverage(f, 0, t), 1);
      }
      for (const Triangle& t : f.triangles) {
        const std::int64_t vx[3] = {t.ax, t.bx, t.cx}, vy[3] = {t.ay, t.by, t.cy};
        for (int e = 0; e < 3; ++e) {
          const std::int64_t ax = vx[e], ay = vy[e], bx = vx[(e + 1) % 3], by = vy[(e + 1) % 3];
          if (ax < s && ay < s) {
            ASSERT_EQ(coverage(f, ax, ay), 1) << "vertex";
          }
          const std::int64_t g = std::gcd(std::abs(bx - ax), std::abs(by - ay));
          for (std::int64_t k = 1; k < std::min<std::int64_t>(g, 4); ++k) {
            const std::int64_t px = ax + (bx - ax) / g * k, py = ay + (by - ay) / g * k;
            if (px < s && py < s) {
              ASSERT_EQ(coverage(f, px, py), 1) << "edge point";
            }
          }
        }
      }
    }
}

// Smooth families: tensor Gauss–Legendre to round-off. Piecewise families: the midpoint rule on a 1024² grid,
// whose error comes from the cells the edges cross (up to h² each, random in sign: ≈ 1e-6 at h = 1/1024).
TEST(Integrands, ReferencesMatchQuadrature) {
  for (std::uint32_t i = 0; i < 3; ++i) {
    for (IntegrandFamily family : {IntegrandFamily::zonePlate, IntegrandFamily::trig, IntegrandFamily::gauss}) {
      const Integrand f = makeIntegrand(family, 5, i);
      const int panels = family == IntegrandFamily::zonePlate ? 64 : 32;
      const double q = integrateSquare([&](double x, double y) { return evaluateAt(f, x, y); }, panels);
      EXPECT_NEAR(q, f.reference, 1e-11) << integrandName(family) << " instance " << i;
    }
    for (IntegrandFamily family : {IntegrandFamily::occlusion, IntegrandFamily::constant, IntegrandFamily::linear}) {
      const Integrand f = makeIntegrand(family, 5, i);
      const int cells = 1024;
      double sum = 0;
      for (int y = 0; y < cells; ++y)
        for (int x = 0; x < cells; ++x) sum += evaluateAt(f, (x + 0.5) / cells, (y + 0.5) / cells);
      EXPECT_NEAR(sum / (double(cells) * cells), f.reference, 1e-5) << integrandName(family) << " instance " << i;
    }
  }
}

TEST(Integrands, ZonePlateReferenceClosedFormAtTheCentre) {
  // κ = 1 centred: ½ + ½·Re[(C(1) + iS(1))²], Fresnel integrals C(1) = 0.7798934003768228, S(1) = 0.4382591473903548.
  IntegrandParams p;
  p.zoneK = 1;
  Integrand f = makeIntegrand(IntegrandFamily::zonePlate, 1, 0, p);
  const double c = 0.7798934003768228, s = 0.4382591473903548;
  f.cx = f.cy = 0.5;
  const double expected = 0.5 + 0.5 * (c * c - s * s);
  const double q = integrateSquare([&](double x, double y) { return evaluateAt(f, x, y); }, 64);
  EXPECT_NEAR(q, expected, 1e-12);
}

// Eq 3: the error of each estimate is Σ f̂(−ω)·S(ω), per realization, to fp64 round-off.
TEST(Prediction, Eq3HoldsPerRealization) {
  const Integrand f = makeIntegrand(IntegrandFamily::trig, 9, 0);
  const auto terms = trigSpectrum(f);
  for (const char* key : {"random", "jitter", "gjitter:0.25", "grid", "sobol.owen"}) {
    const SamplerRun run = makeRun(key, 256, 4);
    const PointSet points = generatePoints(run, 0, 8);
    const std::vector<double> estimates = estimateOnCpu(points, 0, 8, {f});
    for (int r = 0; r < 8; ++r) {
      const std::complex<double> e = spectralError(terms, points, r);
      EXPECT_NEAR(estimates[std::size_t(r)] - f.reference, e.real(), 1e-13) << key << " realization " << r;
      EXPECT_NEAR(e.imag(), 0, 1e-14) << key;
    }
  }
}

// Eq 4 with ⟨S⟩ from independent realizations agrees with the measured bias within 4 combined standard errors;
// for the deterministic grid it is exact.
TEST(Prediction, Eq4MatchesMeasuredBias) {
  const Integrand f = makeIntegrand(IntegrandFamily::trig, 9, 1);
  const auto terms = trigSpectrum(f);
  const int m = 400;
  for (const char* key : {"grid", "jitter", "gjitter:0.25", "gjitter:0.5", "bjitter:0.1", "random"}) {
    const PointSet measured = generatePoints(makeRun(key, 256, 1), 0, m);
    const PointSet spectra = generatePoints(makeRun(key, 256, 2), 0, m);
    const std::vector<double> estimates = estimateOnCpu(measured, 0, m, {f});
    const EstimateSummary s = summarizeEstimates(estimates, m, {f.reference});
    const SpectralPrediction p = predictFromSpectra(terms, spectra);
    const double bound = 4 * std::hypot(s.meanErrorSe, p.biasSe) + 1e-13;
    EXPECT_NEAR(s.meanError, p.bias, bound) << key;
    if (std::string(key) == "grid") {
      EXPECT_NEAR(s.meanError, p.bias, 1e-13);
    }
  }
}

TEST(Convergence, FitRecoversAPowerLaw) {
  std::vector<double> x, y;
  for (double n : {4.0, 16.0, 64.0, 256.0}) x.push_back(n), y.push_back(3 * std::pow(n, -1.5));
  const SlopeFit fit = fitLogLog(x, y);
  EXPECT_NEAR(fit.slope, -1.5, 1e-12);
  EXPECT_NEAR(fit.slopeSe, 0, 1e-12);
  EXPECT_NEAR(std::exp(fit.intercept), 3, 1e-12);
}

TEST(Convergence, SummaryOfKnownEstimates) {
  // Two instances (references 1 and 2), three estimates each.
  const EstimateSummary s = summarizeEstimates({1, 2, 3, 2, 4, 6}, 3, {1, 2});
  EXPECT_NEAR(s.relError, (2.0 / 1 - 1 + 4.0 / 2 - 1) / 2, 1e-15);
  EXPECT_NEAR(s.relVariance, (1.0 / 4 + 4.0 / 16) / 2, 1e-15);
  EXPECT_NEAR(s.meanError, (1.0 + 2.0) / 2, 1e-15);
}

}  // namespace
}  // namespace stochspec
