#include "theory/jitter_theory.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "common/error.h"
#include "common/quadrature.h"

namespace stochspec {
namespace {

constexpr double kPi = std::numbers::pi;

double sinc(double a) { return a == 0 ? 1.0 : std::sin(a) / a; }

// 1 − sin(a)/a: below |a| = 1 the subtraction would cancel (to 0 at a = 1e-8), so sum the Taylor series
// a²/3! − a⁴/5! + …, whose terms fall by at least 20× each; 12 terms reach double precision at |a| = 1.
double oneMinusSinc(double a) {
  if (std::abs(a) >= 1) return 1 - std::sin(a) / a;
  const double a2 = a * a;
  double term = a2 / 6, sum = 0;
  for (int n = 1; n <= 12; ++n) {
    sum += term;
    term *= -a2 / ((2 * n + 2) * (2 * n + 3));
  }
  return sum;
}

// 1 − 2J₁(a)/a: below |a| = 1 by its series Σ_{m≥1} (−1)^{m+1} (a²/4)^m / (m!(m+1)!), so that 1 − φ does not
// cancel; its terms fall by at least 24× each, and 12 terms reach double precision at |a| = 1.
double oneMinusJinc(double a) {
  if (std::abs(a) >= 1) return 1 - 2 * std::cyl_bessel_j(1.0, std::abs(a)) / std::abs(a);
  const double q = a * a / 4;
  double term = q / 2, sum = 0;
  for (int m = 1; m <= 12; ++m) {
    sum += term;
    term *= -q / ((m + 1) * (m + 2));
  }
  return sum;
}

// φ and 1 − φ² from the per-axis arguments a = 2π·s·ω.
double characteristicOf(Offset offset, double ax, double ay) {
  switch (offset) {
    case Offset::none:
      return 1;
    case Offset::gaussian:
      return std::exp(-0.5 * (ax * ax + ay * ay));
    case Offset::box:
      return sinc(ax) * sinc(ay);
    case Offset::disc:
      return 1 - oneMinusJinc(std::hypot(ax, ay));
  }
  return 1;
}

double oneMinusSquareOf(Offset offset, double ax, double ay) {
  switch (offset) {
    case Offset::none:
      return 0;
    case Offset::gaussian:
      return -std::expm1(-(ax * ax + ay * ay));
    case Offset::box: {
      // 1 − φxφy = dx + φx·dy, each term small and positive where φ is near 1; then 1 − φ² = (1 − φ)(1 + φ).
      const double oneMinus = oneMinusSinc(ax) + sinc(ax) * oneMinusSinc(ay);
      return oneMinus * (2 - oneMinus);
    }
    case Offset::disc: {
      const double oneMinus = oneMinusJinc(std::hypot(ax, ay));
      return oneMinus * (2 - oneMinus);
    }
  }
  return 0;
}

// The common shift uniform in [low, low + β)/k per axis: E exp(−2πi ω·t) = exp(−2πi ω(low + β/2)/k)·sinc(πβω/k),
// the characteristic function of a box of half-width β/(2k) about the shift's midpoint.
std::complex<double> shiftCharacteristic(const JitterModel& m, int wx, int wy) {
  if (m.beta == 0 && m.shiftLow == 0) return 1;
  const double turns = double(wx + wy) * (m.shiftLow + m.beta / 2) / m.k;
  const double amplitude = characteristicOf(Offset::box, kPi * m.beta * wx / m.k, kPi * m.beta * wy / m.k);
  return std::polar(amplitude, -2 * kPi * (turns - std::floor(turns)));
}

// σ of a gjitter or bjitter key as a fraction of the grid spacing 1/k (per axis, or the disc's radius): ×k/N for
// `.n`, ×k for `.unit`, ×1/√2 for gjitter `.radial` (an RMS length σ of the 2D offset).
double spacingSigma(const SamplerSpec& spec, int k) {
  const double perAxis =
      spec.radial && spec.family == Family::gjitter ? spec.sigma * std::numbers::sqrt2 / 2 : spec.sigma;
  switch (spec.sigmaUnit) {
    case SigmaUnit::perN:
      return perAxis / k;
    case SigmaUnit::unit:
      return perAxis * k;
    case SigmaUnit::spacing:
      break;
  }
  return perAxis;
}

}  // namespace

std::complex<double> gridSpectrum(int k, int wx, int wy) {
  if (wx % k != 0 || wy % k != 0) return 0;
  return (wx / k + wy / k) % 2 == 0 ? 1.0 : -1.0;
}

double offsetCharacteristic(Offset offset, double scale, double wx, double wy) {
  return characteristicOf(offset, 2 * kPi * scale * wx, 2 * kPi * scale * wy);
}

double offsetOneMinusSquare(Offset offset, double scale, double wx, double wy) {
  return oneMinusSquareOf(offset, 2 * kPi * scale * wx, 2 * kPi * scale * wy);
}

std::complex<double> expectedSpectrum(const JitterModel& m, int wx, int wy) {
  const std::complex<double> grid = gridSpectrum(m.k, wx, wy);
  if (grid == 0.0) return 0;
  return grid * shiftCharacteristic(m, wx, wy) * offsetCharacteristic(m.offset, m.sigma / m.k, wx, wy);
}

double varianceN(const JitterModel& m, int wx, int wy) {
  const double independent = offsetOneMinusSquare(m.offset, m.sigma / m.k, wx, wy);
  if (m.beta == 0 || gridSpectrum(m.k, wx, wy) == 0.0) return independent;
  const double phi = offsetCharacteristic(m.offset, m.sigma / m.k, wx, wy);
  const double shift = offsetOneMinusSquare(Offset::box, m.beta / (2.0 * m.k), wx, wy);
  return independent + double(m.k) * m.k * phi * phi * shift;
}

SpectrumStats expectedStats(const JitterModel& m, int k) {
  SpectrumStats s;
  s.k = k;
  s.n = m.k * m.k;
  const std::size_t cells = std::size_t(k) * std::size_t(k);
  for (auto* channel : {&s.meanRe, &s.meanIm, &s.amplitude, &s.periodogram, &s.variance}) channel->resize(cells);
  for (int wy = -k / 2; wy < k / 2; ++wy)
    for (int wx = -k / 2; wx < k / 2; ++wx) {
      const std::size_t i = s.index(wx, wy);
      const std::complex<double> mean = expectedSpectrum(m, wx, wy);
      s.meanRe[i] = mean.real();
      s.meanIm[i] = mean.imag();
      s.amplitude[i] = std::abs(mean);
      s.variance[i] = varianceN(m, wx, wy);
      s.periodogram[i] = s.n * std::norm(mean) + s.variance[i];  // N⟨|S|²⟩ = N|⟨S⟩|² + N·V
    }
  return s;
}

std::optional<JitterModel> jitterModel(const SamplerSpec& spec, int n) {
  const int k = gridSide(n);
  if (k == 0) return std::nullopt;
  switch (spec.family) {
    case Family::grid:
      return JitterModel{k, Offset::none, 0, 0, 0};
    case Family::ujitter:  // (i + t)/k: the corner-anchored grid, i.e. centres shifted by [−½, ½)/k
      return JitterModel{k, Offset::none, 0, 1, -0.5};
    case Family::jitter:  // uniform in the stratum: centres plus a box of half-width ½ spacing
      return JitterModel{k, Offset::box, 0.5, 0, 0};
    case Family::gjitter:  // the readings of σ rescale it: the model's σ is per axis, in grid spacings
      if (spec.clamp) return std::nullopt;
      return JitterModel{k, Offset::gaussian, spacingSigma(spec, k), 0, 0};
    case Family::bjitter:  // uniform in [−σ, σ)/k per axis, or in the disc of radius σ/k
      if (spec.clamp) return std::nullopt;
      return JitterModel{k, spec.radial ? Offset::disc : Offset::box, spacingSigma(spec, k), 0, 0};
    case Family::ugjitter:  // centres + β·[0, 1)/k, one draw per realization, + Gaussian σ/k per sample
      return JitterModel{k, Offset::gaussian, spec.sigma, spec.beta, 0};
    case Family::random:  // not a grid with independent per-sample offsets: no model here
    case Family::rotgrid:
    case Family::sobol:
    case Family::sobolSkip:
    case Family::sobolShift:
    case Family::sobolLinear:
    case Family::sobolOwen:
    case Family::halton:
    case Family::hammersley:
    case Family::lhs:
    case Family::poisson:
    case Family::poissonMaximal:
      return std::nullopt;
  }
  throw Error(Exit::internal, "jitterModel: family number " + std::to_string(std::uint32_t(spec.family)));
}

namespace {

// E exp(−2πiω·clamp(c + ψ, 0, 1)) for the per-axis offset ψ of scale s (Gaussian N(0, s²) or uniform [−s, s]).
std::complex<double> clampedAxis(Offset offset, double s, double c, int w) {
  const auto phase = [w](double x) { return std::polar(1.0, -2 * kPi * w * x); };
  if (s == 0) return phase(c);
  // The density's support inside (−c, 1 − c), and the masses below −c (at 0) and above 1 − c (at 1).
  const double reach = offset == Offset::gaussian ? 9 * s : s;
  const double lo = std::max(-c, -reach), hi = std::min(1 - c, reach);
  double below = 0, above = 0;
  if (offset == Offset::gaussian) {
    below = 0.5 * std::erfc(c / (s * std::numbers::sqrt2));
    above = 0.5 * std::erfc((1 - c) / (s * std::numbers::sqrt2));
  } else {
    below = std::clamp((s - c) / (2 * s), 0.0, 1.0);
    above = std::clamp((s - (1 - c)) / (2 * s), 0.0, 1.0);
  }
  const auto density = [&](double t) {
    return offset == Offset::gaussian ? std::exp(-0.5 * t * t / (s * s)) / (s * std::sqrt(2 * kPi)) : 0.5 / s;
  };
  std::complex<double> inside = 0;
  if (hi > lo) {
    const int panels = 16 + int(std::ceil(4 * std::abs(w) * (hi - lo)));
    inside = integrate1d([&](double t) { return phase(c + t) * density(t); }, lo, hi, panels);
  }
  return below + above * phase(1.0) + inside;
}

}  // namespace

SpectrumMoments clampedMoments(const SamplerSpec& spec, int n, int wx, int wy) {
  const int k = gridSide(n);
  if (k == 0 || (spec.family != Family::gjitter && spec.family != Family::bjitter) ||
      (spec.family == Family::bjitter && spec.radial))
    throw Error(Exit::usage, "clampedMoments: '" + spec.key + "' is not Gaussian or box jitter on a square grid");
  SamplerSpec wrapped = spec;
  wrapped.clamp = false;
  const JitterModel m = *jitterModel(wrapped, n);
  const double s = m.sigma / k;
  std::complex<double> a[2];
  double b[2];
  for (int axis = 0; axis < 2; ++axis) {
    a[axis] = 0, b[axis] = 0;
    for (int i = 0; i < k; ++i) {
      const std::complex<double> e = clampedAxis(m.offset, s, (i + 0.5) / k, axis == 0 ? wx : wy);
      a[axis] += e / double(k);
      b[axis] += std::norm(e) / k;
    }
  }
  return {a[0] * a[1], 1 - b[0] * b[1]};
}

std::vector<CsvColumn> radialTheoryColumns(const SamplerSpec& spec, int n, int k) {
  const bool parametrized =
      spec.family == Family::gjitter || spec.family == Family::bjitter || spec.family == Family::ugjitter;
  const std::optional<JitterModel> model = jitterModel(spec, n);
  if (!parametrized || !model) return {};
  CsvColumn amplitude{"theory_amplitude", {}}, variance{"theory_variance", {}};
  for (const RadialRow& row : radialAverage(expectedStats(*model, k))) {
    amplitude.values.push_back(row.amplitude);
    variance.values.push_back(row.variance);
  }
  return {amplitude, variance};
}

double exactForm(Offset offset, Quantity quantity, double x, double theta) {
  const double ax = x * std::cos(theta), ay = x * std::sin(theta);
  return quantity == Quantity::amplitude ? characteristicOf(offset, ax, ay) : oneMinusSquareOf(offset, ax, ay);
}

double paperForm(Offset offset, Quantity quantity, double x) {
  const double x2 = x * x;
  switch (offset) {
    case Offset::none:
      return quantity == Quantity::amplitude ? 1 : 0;
    case Offset::gaussian:
      return quantity == Quantity::amplitude ? 1 - x2 / 2 : x2 * (1 + x2 / 2);
    case Offset::box:
      return quantity == Quantity::amplitude ? 1 - x2 / 6 : x2 * (1.0 / 3 + x2 / 45);
    case Offset::disc:
      break;
  }
  throw Error(Exit::internal, "paperForm: the paper has no form for this offset");
}

int paperEquation(Offset offset, Quantity quantity) {
  if (offset == Offset::none) return 0;
  return (offset == Offset::gaussian ? 8 : 10) + (quantity == Quantity::variance ? 1 : 0);
}

double departureX(Offset offset, Quantity quantity, double theta, double threshold) {
  const auto departs = [&](double x) {
    const double exact = exactForm(offset, quantity, x, theta);
    return std::abs(paperForm(offset, quantity, x) - exact) > threshold * std::abs(exact);
  };
  // Scan so that the first crossing is found (the relative error is not monotone once φ nears its zeros),
  // then bisect inside the step that crosses.
  constexpr double kStep = 1e-3, kMax = 20;
  for (double lo = kStep, hi = 2 * kStep; hi <= kMax; lo = hi, hi += kStep) {
    if (!departs(hi)) continue;
    while (hi - lo > 1e-12) {
      const double mid = 0.5 * (lo + hi);
      (departs(mid) ? hi : lo) = mid;
    }
    return hi;
  }
  throw Error(Exit::internal, std::string("departureX: no departure below x = 20 for eq ") +
                                  std::to_string(paperEquation(offset, quantity)));
}

std::vector<Departure> departureTable(const std::vector<double>& thresholds) {
  std::vector<Departure> rows;
  const struct {
    Offset offset;
    double theta;
  } forms[] = {{Offset::gaussian, 0}, {Offset::box, 0}, {Offset::box, kPi / 4}};
  for (const auto& form : forms)
    for (Quantity q : {Quantity::amplitude, Quantity::variance})
      for (double t : thresholds)
        rows.push_back(
            {form.offset, q, paperEquation(form.offset, q), form.theta, t, departureX(form.offset, q, form.theta, t)});
  return rows;
}

const char* offsetName(Offset offset) {
  switch (offset) {
    case Offset::none:
      return "none";
    case Offset::gaussian:
      return "gaussian";
    case Offset::box:
      return "box";
    case Offset::disc:
      return "disc";
  }
  return "";
}

const char* quantityName(Quantity quantity) { return quantity == Quantity::amplitude ? "amplitude" : "variance"; }

}  // namespace stochspec
