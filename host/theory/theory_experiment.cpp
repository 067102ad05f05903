#include "theory/theory_experiment.h"

#include <toml++/toml.h>

#include <charconv>
#include <cmath>
#include <complex>
#include <cstdio>
#include <initializer_list>
#include <limits>
#include <map>
#include <numbers>
#include <utility>

#include "common/error.h"
#include "common/limits.h"
#include "io/csv_comments.h"
#include "io/experiment.h"
#include "io/toml_fields.h"
#include "samplers/sampler_key.h"

namespace stochspec {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

void squareSide(const TomlFields& f, long long n) {
  if (gridSide(n) == 0) f.fail("n", "'n' must be a square number of points k×k (got " + std::to_string(n) + ")");
}

std::string format(const char* pattern, double value) {
  char buf[64];
  std::snprintf(buf, sizeof buf, pattern, value);
  return buf;
}

// Appends ",v" for each value (%.9g; nan and inf spelled as C prints them, which numpy reads).
void appendRow(std::string& text, std::initializer_list<double> values) {
  bool first = true;
  for (double v : values) {
    text += (first ? "" : ",") + format("%.9g", v);
    first = false;
  }
  text += "\n";
}

int positiveMod(int a, int k) { return ((a % k) + k) % k; }

const char* formDescription(Offset offset, Quantity quantity, double theta) {
  const bool diagonal = theta != 0;
  if (offset == Offset::gaussian)
    return quantity == Quantity::amplitude ? "Gaussian, ratio 1 − x²/2 (exact e^(−x²/2))"
                                           : "Gaussian, N·V ≈ x²(1 + x²/2) (exact 1 − e^(−x²))";
  if (quantity == Quantity::amplitude)
    return diagonal ? "box, ratio 1 − x²/6 (exact sinc²(x/√2))" : "box, ratio 1 − x²/6 (exact sinc x)";
  return diagonal ? "box, N·V ≈ x²(1/3 + x²/45) (exact 1 − sinc⁴(x/√2))"
                  : "box, N·V ≈ x²(1/3 + x²/45) (exact 1 − sinc² x)";
}

}  // namespace

TheoryExperiment loadTheoryExperiment(const std::filesystem::path& path) {
  const std::string file = path.string();
  const toml::table root = parseExperimentFile(file);
  const TomlFields f(root, file, "the theory experiment");
  TheoryExperiment ex;
  ex.file = path;
  ex.kind = f.text("kind", "");
  ex.name = f.fileName("name", path.stem().string());
  ex.description = f.text("description", "");
  if (ex.kind == "fig4") {
    f.onlyKeys({"kind", "name", "description", "plot", "n", "k", "realizations", "seed", "sampler", "sigmas"});
    ex.n = int(f.integer("n", ex.n, kPointsBound));
    squareSide(f, ex.n);
    ex.k = int(f.integer("k", ex.k, kGridBound));
    if (ex.k % 2 != 0) f.fail("k", "'k' (the frequency grid K) must be even (got " + std::to_string(ex.k) + ")");
    ex.realizations = int(f.integer("realizations", ex.realizations, kVarianceRealizationsBound));
    ex.seed = std::uint32_t(f.integer("seed", ex.seed, kSeedBound));
    ex.sampler = f.text("sampler", "gjitter");
    if (ex.sampler != "gjitter" && ex.sampler != "bjitter")
      f.fail("sampler", "'sampler' must be gjitter (eq 8, 9) or bjitter (eq 10, 11), got '" + ex.sampler + "'");
    ex.sigmas = f.increasing("sigmas");
    for (double sigma : ex.sigmas)
      f.at("sigmas", [&] { parseSamplerKey(fig4Key(ex, sigma)); });  // σ < 0 or beyond the bound: before any work
  } else if (ex.kind == "fig11") {
    f.onlyKeys({"kind", "name", "description", "plot", "n", "sigmas", "omega_max", "samples"});
    ex.n = int(f.integer("n", ex.n, kPointsBound));
    squareSide(f, ex.n);
    ex.sigmas = f.increasing("sigmas");
    if (ex.sigmas.front() <= 0 || ex.sigmas.back() > kMaxSigma) f.fail("sigmas", "σ must be > 0 and ≤ 1000");
    ex.omegaMax = f.number("omega_max", ex.omegaMax);
    if (!(ex.omegaMax > 0) || ex.omegaMax > 1e6) f.fail("omega_max", "'omega_max' must be in (0, 10^6]");
    ex.samples = int(f.integer("samples", ex.samples, {"'samples'", 2, 100000}));
  } else if (ex.kind == "departures") {
    f.onlyKeys({"kind", "name", "description", "plot", "thresholds"});
    ex.thresholds = f.increasing("thresholds");
    if (ex.thresholds.front() <= 0 || ex.thresholds.back() >= 1)
      f.fail("thresholds", "thresholds are relative departures in (0, 1)");
  } else {
    f.fail("kind", "'kind' must be fig4, fig11 or departures" + (ex.kind.empty() ? "" : ", got '" + ex.kind + "'"));
  }
  const PlotChoice plot = loadPlot(f, ex.name);
  ex.plotScript = plot.script;
  ex.plotTitle = plot.title;
  return ex;
}

std::string fig4Key(const TheoryExperiment& ex, double sigma) {
  char text[32];
  const auto [end, ec] = std::to_chars(text, text + sizeof text, sigma);  // shortest round trip: "gjitter:0.05"
  return ex.sampler + ":" + std::string(text, end);
}

// Standard errors (what the measured columns are good to):
// - Ratio: the measured ⟨S⟩ at ω is the mean of M realizations, so E|⟨S⟩^ − ⟨S⟩|² = V(S)/M with V(S) = N·V/N;
//   |⟨S⟩^| moves by at most that much. Aliases are correlated with one another (ω − ω′ is an alias), so the ring's
//   error is bounded by the mean of theirs, not divided by √count.
// - Variance: for a complex Gaussian S (a sum of N independent terms), the unbiased N·V̂ has variance
//   2(σre⁴ + σim⁴ + 2σ_re,im²)/(M − 1) ≤ 2(N·V)²/(M − 1). S(ω) and S(ω′) are uncorrelated unless ω ∓ ω′ ≡ 0
//   (mod k) (the grid sum Σ exp(−2πi(ω ∓ ω′)·c) vanishes otherwise), hence independent when Gaussian; inside
//   one such class (which includes −ω, identical by symmetry) the errors may add up fully. So the ring mean's
//   standard error is at most √(Σ_class (Σ_i √(2/(M − 1))·N·V_i)²) / count.
std::vector<Fig4Ring> fig4Rings(const SpectrumStats& measured, const JitterModel& model, double sigma) {
  const int half = measured.k / 2, k = model.k, n = k * k, m = measured.realizations;
  const double scale = model.sigma / k;
  std::vector<Fig4Ring> rings(std::size_t(std::max(half - 1, 0)));
  std::vector<std::map<int, double>> classSd(rings.size());
  for (int wy = -half; wy < half; ++wy)
    for (int wx = -half; wx < half; ++wx) {
      const long r = std::lround(std::sqrt(double(wx * wx + wy * wy)));  // radialAverage's rings (stats.cpp)
      if (r < 1 || r >= half) continue;
      Fig4Ring& ring = rings[std::size_t(r - 1)];
      const std::size_t i = measured.index(wx, wy);
      const double x = 2 * kPi * scale * std::hypot(double(wx), double(wy));
      ring.count += 1;
      ring.ratioExact += std::abs(offsetCharacteristic(model.offset, scale, wx, wy));
      ring.ratioPaper += std::abs(paperForm(model.offset, Quantity::amplitude, x));
      ring.varianceExact += varianceN(model, wx, wy);
      ring.variancePaper += paperForm(model.offset, Quantity::variance, x);
      ring.varianceMeasured += measured.variance[i];
      const int a = positiveMod(wx, k), b = positiveMod(wy, k);
      const int cls = std::min(a * k + b, positiveMod(-a, k) * k + positiveMod(-b, k));
      classSd[std::size_t(r - 1)][cls] += std::sqrt(2.0 / (m - 1)) * measured.variance[i];
      const double grid = std::abs(gridSpectrum(k, wx, wy));
      if (grid == 0) continue;
      ring.aliases += 1;
      ring.ratioExactAliases += std::abs(expectedSpectrum(model, wx, wy)) / grid;
      ring.ratioMeasured += measured.amplitude[i] / grid;
      ring.ratioStderr += std::sqrt(measured.variance[i] / n / m) / grid;
    }
  for (std::size_t r = 0; r < rings.size(); ++r) {
    Fig4Ring& ring = rings[r];
    ring.sigma = sigma;
    ring.radius = int(r + 1);
    double sumSquares = 0;
    for (const auto& [cls, sd] : classSd[r]) sumSquares += sd * sd;
    ring.varianceStderr = std::sqrt(sumSquares) / ring.count;
    ring.ratioExact /= ring.count, ring.ratioPaper /= ring.count;
    ring.varianceExact /= ring.count, ring.variancePaper /= ring.count, ring.varianceMeasured /= ring.count;
    if (ring.aliases == 0) {
      ring.ratioMeasured = ring.ratioExactAliases = ring.ratioStderr = kNaN;
    } else {
      ring.ratioMeasured /= ring.aliases, ring.ratioExactAliases /= ring.aliases, ring.ratioStderr /= ring.aliases;
    }
  }
  return rings;
}

double Fig11Point::amplitudeRatioExact() const { return std::abs(boxAmplitude) / std::abs(gaussianAmplitude); }
double Fig11Point::amplitudeRatioPaper() const { return std::abs(eq10) / std::abs(eq8); }
double Fig11Point::varianceRatioExact() const { return boxVariance / gaussianVariance; }
double Fig11Point::varianceRatioPaper() const { return eq11 / eq9; }

std::vector<Fig11Point> fig11Points(const TheoryExperiment& ex) {
  const int k = gridSide(ex.n);
  std::vector<Fig11Point> points;
  for (double sigma : ex.sigmas)
    for (int i = 1; i <= ex.samples; ++i) {
      Fig11Point p;
      p.sigma = sigma;
      p.omega = ex.omegaMax * i / ex.samples;  // from above 0: both variances vanish at ω = 0
      p.x = 2 * kPi * sigma / k * p.omega;
      p.gaussianAmplitude = exactForm(Offset::gaussian, Quantity::amplitude, p.x, 0);
      p.boxAmplitude = exactForm(Offset::box, Quantity::amplitude, p.x, 0);
      p.eq8 = paperForm(Offset::gaussian, Quantity::amplitude, p.x);
      p.eq10 = paperForm(Offset::box, Quantity::amplitude, p.x);
      p.gaussianVariance = exactForm(Offset::gaussian, Quantity::variance, p.x, 0);
      p.boxVariance = exactForm(Offset::box, Quantity::variance, p.x, 0);
      p.eq9 = paperForm(Offset::gaussian, Quantity::variance, p.x);
      p.eq11 = paperForm(Offset::box, Quantity::variance, p.x);
      points.push_back(p);
    }
  return points;
}

std::string fig4Csv(const std::vector<Fig4Ring>& rings, const std::vector<std::string>& comments) {
  std::string text = csvComments(comments);
  text +=
      "sigma,radius,count,aliases,ratio_exact,ratio_paper,ratio_measured,ratio_exact_aliases,ratio_stderr,"
      "variance_exact,variance_paper,variance_measured,variance_stderr\n";
  for (const Fig4Ring& r : rings)
    appendRow(text, {r.sigma, double(r.radius), double(r.count), double(r.aliases), r.ratioExact, r.ratioPaper,
                     r.ratioMeasured, r.ratioExactAliases, r.ratioStderr, r.varianceExact, r.variancePaper,
                     r.varianceMeasured, r.varianceStderr});
  return text;
}

std::string fig11Csv(const std::vector<Fig11Point>& points, const std::vector<std::string>& comments) {
  std::string text = csvComments(comments);
  text +=
      "sigma,omega,x,gaussian_amplitude,box_amplitude,eq8,eq10,amplitude_ratio_exact,amplitude_ratio_paper,"
      "gaussian_variance,box_variance,eq9,eq11,variance_ratio_exact,variance_ratio_paper\n";
  for (const Fig11Point& p : points)
    appendRow(text, {p.sigma, p.omega, p.x, p.gaussianAmplitude, p.boxAmplitude, p.eq8, p.eq10, p.amplitudeRatioExact(),
                     p.amplitudeRatioPaper(), p.gaussianVariance, p.boxVariance, p.eq9, p.eq11, p.varianceRatioExact(),
                     p.varianceRatioPaper()});
  return text;
}

std::string departuresCsv(const std::vector<Departure>& rows, const std::vector<std::string>& comments) {
  std::string text = csvComments(comments);
  text += "equation,offset,quantity,direction_deg,threshold,x,sigma_omega\n";
  for (const Departure& d : rows) {
    text += std::to_string(d.equation) + "," + offsetName(d.offset) + "," + quantityName(d.quantity) + ",";
    appendRow(text, {d.theta * 180 / kPi, d.threshold, d.x, d.x / (2 * kPi)});
  }
  return text;
}

std::string departuresMarkdown(const std::vector<Departure>& rows, const std::vector<double>& thresholds) {
  std::string text = "| eq | paper form (exact form) | direction of ω |";
  std::string rule = "|---|---|---|";
  for (double t : thresholds) {
    const std::string pct = format("%g %%", t * 100);
    text += " 2πσ\\|ω\\| at " + pct + " | σ\\|ω\\| at " + pct + " |";
    rule += "---|---|";
  }
  text += "\n" + rule + "\n";
  for (std::size_t i = 0; i < rows.size(); i += thresholds.size()) {
    const Departure& d = rows[i];
    text += "| " + std::to_string(d.equation) + " | " + formDescription(d.offset, d.quantity, d.theta) + " | " +
            (d.offset == Offset::gaussian ? "any"
             : d.theta == 0               ? "axis"
                                          : "diagonal") +
            " |";
    for (std::size_t j = 0; j < thresholds.size(); ++j)
      text += " " + format("%.4f", rows[i + j].x) + " | " + format("%.4f", rows[i + j].x / (2 * kPi)) + " |";
    text += "\n";
  }
  return text;
}

}  // namespace stochspec
