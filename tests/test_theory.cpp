// The closed forms of host/theory: the exact spectra of jittered grids against direct sums and long-double series,
// the paper's second-order forms against them (eq 8–11), the departure table, and the theory experiment files.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <complex>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <sstream>
#include <string>

#include "common/error.h"
#include "io/spectrum_files.h"
#include "samplers/cpu_samplers.h"
#include "temp_dir.h"
#include "theory/jitter_theory.h"
#include "theory/theory_experiment.h"

namespace stochspec {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr long double kPiL = 3.141592653589793238462643383279502884L;

JitterModel modelOf(const std::string& key, int n) {
  const auto model = jitterModel(parseSamplerKey(key), n);
  EXPECT_TRUE(model.has_value()) << key;
  return model.value_or(JitterModel{});
}

bool bitwiseEqual(const std::vector<double>& a, const std::vector<double>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0;
}

TEST(GridSpectrum, MatchesTheDirectSumOfTheCellCentresForEvenAndOddK) {
  for (int k : {1, 4, 5}) {
    for (int wy = -12; wy <= 12; ++wy)
      for (int wx = -12; wx <= 12; ++wx) {
        std::complex<double> sum = 0;
        for (int l = 0; l < k; ++l)
          for (int i = 0; i < k; ++i) sum += std::polar(1.0, -2 * kPi * (wx * (i + 0.5) + wy * (l + 0.5)) / k);
        EXPECT_LE(std::abs(sum / double(k * k) - gridSpectrum(k, wx, wy)), 1e-12)
            << "k = " << k << ", ω = (" << wx << ", " << wy << ")";
      }
  }
}

TEST(JitterTheory, ZeroSigmaIsTheGridExactlyWithZeroVarianceAndNoNaN) {
  // σ → 0 (and hard case 7, σ = 0 exactly): every model collapses to the grid, bit for bit.
  const int n = 256, k = 64;
  const SpectrumStats grid = expectedStats(modelOf("grid", n), k);
  for (const char* key : {"gjitter:0", "bjitter:0", "ugjitter:0,0"}) {
    SCOPED_TRACE(key);
    const SpectrumStats s = expectedStats(modelOf(key, n), k);
    EXPECT_TRUE(bitwiseEqual(s.meanRe, grid.meanRe));
    EXPECT_TRUE(bitwiseEqual(s.meanIm, grid.meanIm));
    EXPECT_TRUE(bitwiseEqual(s.periodogram, grid.periodogram));
    for (double v : s.variance) ASSERT_EQ(v, 0.0);
    for (double v : s.variance) ASSERT_FALSE(std::signbit(v));
  }
  for (std::size_t i = 0; i < grid.amplitude.size(); ++i) {
    ASSERT_TRUE(grid.amplitude[i] == 0.0 || grid.amplitude[i] == 1.0);
    ASSERT_EQ(grid.periodogram[i], grid.amplitude[i] * n);
  }
  // Arbitrarily small σ: finite, non-negative, and the variance ∝ σ² (no cancellation to 0).
  for (double sigma : {1e-300, 1e-150, 1e-20}) {
    JitterModel g{16, Offset::gaussian, sigma, 0, 0}, b{16, Offset::box, sigma, 0, 0};
    for (const JitterModel& m : {g, b}) {
      const double v = varianceN(m, 3, 5);
      const double leading = (m.offset == Offset::gaussian ? 1.0 : 1.0 / 3) * std::pow(2 * kPi * sigma / 16, 2) * 34;
      EXPECT_TRUE(std::isfinite(v));
      if (leading > 1e-300) {
        EXPECT_NEAR(v / leading, 1.0, 1e-12) << offsetName(m.offset) << " σ = " << sigma;
      }
      EXPECT_EQ(std::abs(expectedSpectrum(m, 16, -32)), 1.0);
    }
  }
}

// Long-double references for hard case 6: 1 − e^{−y} by its series for y < 1, and 1 − (sinc a·sinc b)² by the
// sinc series for |a|, |b| < 1 (30 terms, past long double precision there); above 1 nothing cancels and the
// direct forms serve.
long double gaussianReference(long double y) {
  if (y >= 1) return 1 - std::exp(-y);
  long double term = y, sum = 0;
  for (int n = 1; n < 30; ++n) sum += term, term *= -y / (n + 1);
  return sum;
}

long double sincReference(long double a) {
  long double term = 1, sum = 0;
  for (int n = 0; n < 30; ++n) sum += term, term *= -a * a / ((2 * n + 2) * (2 * n + 3));
  return sum;
}

long double oneMinusSincReference(long double a) {
  long double term = a * a / 6, sum = 0;
  for (int n = 1; n < 30; ++n) sum += term, term *= -a * a / ((2 * n + 2) * (2 * n + 3));
  return sum;
}

// 1 − p² with p = sinc a·sinc b, from 1 − p = (1 − sinc a) + sinc a·(1 − sinc b), so nothing cancels.
long double boxReference(long double a, long double b) {
  if (std::abs(a) >= 1 || std::abs(b) >= 1) {
    const auto s = [](long double t) { return t == 0 ? 1.0L : std::sin(t) / t; };
    return 1 - s(a) * s(a) * s(b) * s(b);
  }
  const long double d = oneMinusSincReference(a) + sincReference(a) * oneMinusSincReference(b);
  return d * (2 - d);
}

TEST(JitterTheory, OneMinusPhiSquaredIsAccurateDownToSigmaOneMillionth) {
  // hard case 6: V = −expm1(−4π²σ²|ω|²)/N. With 1 − exp(…) the variance at σ = 1e-6, |ω| = 1 would be
  // 4e-11 known to 3e-6 only; expm1 (and the 1 − sinc series) keep it to a few ulp.
  for (double s : {1e-2, 1e-3, 1e-4, 1e-5, 1e-6}) {
    for (auto [wx, wy] : {std::pair{1, 0}, {3, 4}, {37, -21}, {255, 255}}) {
      SCOPED_TRACE("σ = " + std::to_string(s) + ", ω = (" + std::to_string(wx) + ", " + std::to_string(wy) + ")");
      const long double sl = s, w2 = double(wx * wx + wy * wy);
      const long double y = 4 * kPiL * kPiL * sl * sl * w2;
      const double g = offsetOneMinusSquare(Offset::gaussian, s, wx, wy);
      EXPECT_NEAR(g / double(gaussianReference(y)), 1.0, 1e-14);
      const long double a = 2 * kPiL * s * wx, b = 2 * kPiL * s * wy;
      const double bx = offsetOneMinusSquare(Offset::box, s, wx, wy);
      EXPECT_NEAR(bx / double(boxReference(a, b)), 1.0, 1e-13);
    }
  }
  // The test has teeth: the naive form is visibly off at the smallest σ.
  const double y = 4 * kPi * kPi * 1e-12;
  EXPECT_GT(std::abs((1 - std::exp(-y)) / double(gaussianReference(y)) - 1), 1e-8);
}

TEST(PaperForms, AgreeWithTheExactFormsToSecondOrder) {
  // (paper − exact)/x⁴ stays bounded as x = 2πσ|ω| → 0 and tends to the quartic coefficients worked out from the
  // series: eq 8 −1/8, eq 9 +1 (the paper's +x⁴/2 against the exact −x⁴/2), eq 10 −1/120 along an axis and
  // −1/90 on the diagonal, eq 11 +1/15 along an axis (x⁴/45 against −2x⁴/45) and +13/180 on the diagonal.
  const struct {
    Offset offset;
    Quantity quantity;
    double theta, coefficient;
  } cases[] = {
      {Offset::gaussian, Quantity::amplitude, 0, -1.0 / 8}, {Offset::gaussian, Quantity::variance, 0.7, 1},
      {Offset::box, Quantity::amplitude, 0, -1.0 / 120},    {Offset::box, Quantity::amplitude, kPi / 4, -1.0 / 90},
      {Offset::box, Quantity::variance, 0, 1.0 / 15},       {Offset::box, Quantity::variance, kPi / 4, 13.0 / 180}};
  for (const auto& c : cases) {
    SCOPED_TRACE(std::string(offsetName(c.offset)) + " " + quantityName(c.quantity) +
                 " θ = " + std::to_string(c.theta));
    for (double x = 0.3; x > 0.005; x /= 1.5) {
      const double error = paperForm(c.offset, c.quantity, x) - exactForm(c.offset, c.quantity, x, c.theta);
      EXPECT_LE(std::abs(error) / std::pow(x, 4), 2 * std::abs(c.coefficient)) << "x = " << x;
    }
    const double x = 0.01;
    const double error = paperForm(c.offset, c.quantity, x) - exactForm(c.offset, c.quantity, x, c.theta);
    EXPECT_NEAR(error / std::pow(x, 4) / c.coefficient, 1.0, 2e-3);
  }
  EXPECT_EQ(paperEquation(Offset::gaussian, Quantity::amplitude), 8);
  EXPECT_EQ(paperEquation(Offset::gaussian, Quantity::variance), 9);
  EXPECT_EQ(paperEquation(Offset::box, Quantity::amplitude), 10);
  EXPECT_EQ(paperEquation(Offset::box, Quantity::variance), 11);
}

TEST(PaperForms, DepartureTableMarksTheFirstCrossingOfEachThreshold) {
  const std::vector<Departure> table = departureTable({0.01, 0.1});
  ASSERT_EQ(table.size(), 12u);
  for (const Departure& d : table) {
    SCOPED_TRACE("eq " + std::to_string(d.equation) + " θ = " + std::to_string(d.theta) + " threshold " +
                 std::to_string(d.threshold));
    const auto departure = [&](double x) {
      const double exact = exactForm(d.offset, d.quantity, x, d.theta);
      return std::abs(paperForm(d.offset, d.quantity, x) - exact) / std::abs(exact);
    };
    EXPECT_NEAR(departure(d.x), d.threshold, 1e-8 * d.threshold);
    for (double x = d.x / 100; x < d.x * (1 - 1e-9); x += d.x / 100) EXPECT_LE(departure(x), d.threshold) << x;
  }
  // From the quartic terms: eq 9's relative error is ≈ x², so 1 % near x = 0.1; eq 8's ≈ x⁴/8 → near 0.53.
  EXPECT_NEAR(table[2].x, 0.1, 2e-3);
  EXPECT_NEAR(table[0].x, 0.52, 0.02);
  EXPECT_LT(table[2].x, table[3].x);  // 1 % comes before 10 %
}

TEST(JitterTheory, KeysMapToTheirModels) {
  EXPECT_FALSE(jitterModel(parseSamplerKey("random"), 256).has_value());
  EXPECT_FALSE(jitterModel(parseSamplerKey("poisson"), 256).has_value());
  EXPECT_FALSE(jitterModel(parseSamplerKey("gjitter:0.1"), 250).has_value());  // not a square
  // Jittered sampling is box jitter of half-width half a cell, exactly.
  const SpectrumStats a = expectedStats(modelOf("jitter", 64), 32), b = expectedStats(modelOf("bjitter:0.5", 64), 32);
  EXPECT_TRUE(bitwiseEqual(a.meanRe, b.meanRe) && bitwiseEqual(a.variance, b.variance));
  // Uniform jitter (and ugjitter with β = 1) is unbiased: ⟨S⟩ = 0 at every alias but DC, whose N·V is N·φ².
  for (const char* key : {"ujitter", "ugjitter:1,0"}) {
    const JitterModel m = modelOf(key, 64);
    EXPECT_EQ(std::abs(expectedSpectrum(m, 0, 0)), 1.0);
    EXPECT_EQ(varianceN(m, 0, 0), 0.0);
    EXPECT_LT(std::abs(expectedSpectrum(m, 8, -16)), 1e-15) << key;
    EXPECT_NEAR(varianceN(m, 8, -16), 64.0, 1e-12) << key;
    EXPECT_EQ(varianceN(m, 3, 1), 0.0) << key;  // off the aliases a shifted grid is still 0
  }
  // ugjitter: the common shift adds N·φ²·(1 − |φ_shift|²) at the aliases only.
  const JitterModel ug = modelOf("ugjitter:0.5,0.25", 64), g = modelOf("gjitter:0.25", 64);
  const double phi = offsetCharacteristic(Offset::gaussian, 0.25 / 8, 8, 0);
  const double shift = std::sin(kPi * 0.5) / (kPi * 0.5);  // sinc(πβ·1), one cell of shift per alias step
  EXPECT_NEAR(varianceN(ug, 8, 0), varianceN(g, 8, 0) + 64 * phi * phi * (1 - shift * shift), 1e-12);
  EXPECT_NEAR(std::abs(expectedSpectrum(ug, 8, 0)), phi * shift, 1e-15);
  EXPECT_EQ(varianceN(ug, 3, 5), varianceN(g, 3, 5));
  // The readings of σ are rescalings of the per-axis σ in grid spacings (k = 8 for N = 64); a clamped border has
  // no closed form on the torus.
  EXPECT_DOUBLE_EQ(modelOf("gjitter.n:0.8", 64).sigma, 0.1);
  EXPECT_DOUBLE_EQ(modelOf("bjitter.unit:0.01", 64).sigma, 0.08);
  EXPECT_DOUBLE_EQ(modelOf("gjitter.radial:0.5", 64).sigma, 0.5 / std::sqrt(2.0));
  EXPECT_EQ(modelOf("bjitter.unit:0.01", 64).offset, Offset::box);
  EXPECT_FALSE(jitterModel(parseSamplerKey("gjitter.clamp:0.1"), 64).has_value());
}

TEST(JitterTheory, DiscOffsetIsTheAiryPatternWithoutCancellation) {
  // bjitter.radial: φ(ω) = 2J₁(a)/a, a = 2π·s·|ω| — isotropic, 1 − a²/8 + a⁴/192 − … at small a (the series the
  // form uses below a = 1, continuous with the Bessel function above it), first zero at a = 3.8317.
  const double s = 0.01;
  const auto a = [s](double w) { return 2 * kPi * s * w; };
  EXPECT_NEAR(offsetCharacteristic(Offset::disc, s, 3, 4), 2 * std::cyl_bessel_j(1.0, a(5)) / a(5), 1e-15);
  EXPECT_EQ(offsetCharacteristic(Offset::disc, s, 3, 4), offsetCharacteristic(Offset::disc, s, 5, 0));
  const double w1 = 1 / (2 * kPi * s);                   // a = 1
  for (double w : {w1 * (1 - 1e-12), w1 * (1 + 1e-12)})  // both sides of the switch
    EXPECT_NEAR(offsetCharacteristic(Offset::disc, s, w, 0), 2 * std::cyl_bessel_j(1.0, a(w)) / a(w), 1e-15);
  EXPECT_NEAR(offsetCharacteristic(Offset::disc, s, 3.8317059702 * w1, 0), 0, 1e-10);
  for (double x : {1e-3, 1e-6, 1e-9}) {  // 1 − φ² = a²/4 − … to full relative precision
    const double w = x * w1;
    EXPECT_NEAR(offsetOneMinusSquare(Offset::disc, s, w, 0) / (x * x / 4), 1 - x * x * 5 / 48, 1e-14) << x;
  }
  const auto model = jitterModel(parseSamplerKey("bjitter.unit.radial:0.05"), 64);
  ASSERT_TRUE(model.has_value());
  EXPECT_EQ(model->offset, Offset::disc);
  EXPECT_DOUBLE_EQ(model->sigma, 0.4);  // the disc's radius in spacings (k = 8), not divided by √2
  EXPECT_THROW(paperForm(Offset::disc, Quantity::amplitude, 0.1), Error);
}

TEST(JitterTheory, ClampedBorderMeasuresItsMomentsAndNotTheTorus) {
  // ⟨S⟩ and N·V of the CPU twin's points (identical to the device's) against clampedMoments: ⟨S⟩ within 5 SE,
  // N·V within 15% (its relative sd is √(2/M) ≈ 2%); and the torus forms are off by more than 10 SE somewhere.
  const int n = 16, m = 4000;
  const std::pair<int, int> freqs[] = {{1, 0}, {4, 0}, {3, 2}, {4, 4}, {0, 8}, {2, 5}};
  for (const char* key : {"gjitter.clamp:1", "bjitter.clamp:1", "gjitter.unit.clamp:0.1"}) {
    SCOPED_TRACE(key);
    const SamplerSpec spec = parseSamplerKey(key);
    const PointSet set = generatePoints({spec, n, 5}, 0, m);
    SamplerSpec wrapped = spec;
    wrapped.clamp = false;
    int distinguished = 0;
    for (const auto& [wx, wy] : freqs) {
      std::vector<std::complex<double>> s(m);
      std::complex<double> mean = 0;
      for (int r = 0; r < m; ++r) {
        for (int j = 0; j < n; ++j)
          s[r] += std::polar(1.0, -2 * kPi * (wx * (set.x(r, j) * 0x1p-32) + wy * (set.y(r, j) * 0x1p-32))) / double(n);
        mean += s[r] / double(m);
      }
      double variance = 0;
      for (const auto& v : s) variance += std::norm(v - mean) / (m - 1);
      const SpectrumMoments t = clampedMoments(spec, n, wx, wy);
      const double se = std::sqrt(t.varianceN / n / m);
      EXPECT_LT(std::abs(mean - t.mean), 5 * se + 1e-9) << wx << "," << wy << ": " << mean << " vs " << t.mean;
      EXPECT_NEAR(n * variance, t.varianceN, 0.15 * t.varianceN) << wx << "," << wy;
      distinguished += std::abs(expectedSpectrum(*jitterModel(wrapped, n), wx, wy) - t.mean) > 10 * se;
    }
    EXPECT_GT(distinguished, 0);
  }
  // Where no sample leaves the square, clamping changes nothing and the moments are the torus's.
  const SamplerSpec inside = parseSamplerKey("bjitter.clamp:0.4");
  const JitterModel torus = modelOf("bjitter:0.4", 64);
  for (const auto& [wx, wy] : freqs) {
    const SpectrumMoments t = clampedMoments(inside, 64, wx * 2, wy * 2);
    EXPECT_LT(std::abs(t.mean - expectedSpectrum(torus, wx * 2, wy * 2)), 1e-12);
    EXPECT_NEAR(t.varianceN, varianceN(torus, wx * 2, wy * 2), 1e-12);
  }
}

TEST(JitterTheory, RadialTheoryColumnsAreRingMeansAndAppearInTheCsv) {
  EXPECT_TRUE(radialTheoryColumns(parseSamplerKey("random"), 256, 64).empty());
  EXPECT_TRUE(radialTheoryColumns(parseSamplerKey("jitter"), 256, 64).empty());  // its CSV keeps its columns
  EXPECT_EQ(radialTheoryColumns(parseSamplerKey("ugjitter:0.5,0.1"), 256, 64).size(), 2u);
  const auto columns = radialTheoryColumns(parseSamplerKey("gjitter:0.25"), 256, 64);
  ASSERT_EQ(columns.size(), 2u);
  EXPECT_EQ(columns[0].name, "theory_amplitude");
  EXPECT_EQ(columns[1].name, "theory_variance");
  const std::vector<RadialRow> rows = radialAverage(expectedStats(modelOf("gjitter:0.25", 256), 64));
  ASSERT_EQ(columns[1].values.size(), rows.size());
  EXPECT_EQ(columns[0].values[0], 1.0);  // DC
  EXPECT_EQ(columns[1].values[0], 0.0);
  EXPECT_EQ(columns[0].values[16], rows[16].amplitude);  // the first alias ring: 4 aliases of amplitude φ(16)
  EXPECT_NEAR(columns[0].values[16] * double(rows[16].count) / 4, std::exp(-2 * kPi * kPi * 0.25 * 0.25), 1e-12);

  const fs::path path = fs::temp_directory_path() / ("stochspec-theory-" + std::to_string(::getpid()) + ".csv");
  writeRadialCsv(path, rows, {"sampler: gjitter:0.25"}, columns);
  std::ifstream in(path);
  std::string comment, header, first;
  std::getline(in, comment), std::getline(in, header), std::getline(in, first);
  fs::remove(path);
  EXPECT_EQ(header, "radius,count,periodogram,amplitude,variance,anisotropy_db,theory_amplitude,theory_variance");
  EXPECT_EQ(first.substr(first.size() - 4), ",1,0");
  EXPECT_THROW(writeRadialCsv(path, rows, {}, {{"short", {1.0}}}), Error);
}

// ---- experiment files ---------------------------------------------------------------------------------------

class TheoryFiles : public TempDirTest {
 protected:
  fs::path write(const std::string& text) const { return TempDirTest::write("t.toml", text); }
  // The message of the Error that loading `text` throws, or "" if it loads.
  std::string errorOf(const std::string& text, Exit expected) const {
    try {
      loadTheoryExperiment(write(text));
    } catch (const Error& e) {
      EXPECT_EQ(int(e.code()), int(expected)) << e.what();
      return e.what();
    }
    return "";
  }
};

TEST_F(TheoryFiles, BadValuesAreUsageErrorsNamingTheLine) {
  EXPECT_NE(errorOf("kind = \"fig5\"\n", Exit::usage).find("t.toml:1:"), std::string::npos);
  EXPECT_NE(errorOf("kind = \"fig4\"\nn = 250\nsigmas = [0.1]\n", Exit::usage).find("t.toml:2:"), std::string::npos);
  EXPECT_NE(errorOf("kind = \"fig4\"\nsigmas = [0.2, 0.1]\n", Exit::usage).find("t.toml:2:"), std::string::npos);
  EXPECT_NE(errorOf("kind = \"fig4\"\nsigmas = [-0.1]\n", Exit::usage).find("σ must be"), std::string::npos);
  EXPECT_NE(errorOf("kind = \"fig4\"\nsampler = \"jitter\"\nsigmas = [0.1]\n", Exit::usage).find("t.toml:2:"),
            std::string::npos);
  EXPECT_NE(errorOf("kind = \"fig4\"\nrealizations = 1\nsigmas = [0.1]\n", Exit::usage).find("t.toml:2:"),
            std::string::npos);
  EXPECT_NE(errorOf("kind = \"fig11\"\nsigmas = [0.0, 0.1]\n", Exit::usage).find("> 0"), std::string::npos);
  EXPECT_NE(errorOf("kind = \"departures\"\nthresholds = [0.1, 2]\n", Exit::usage).find("(0, 1)"), std::string::npos);
  EXPECT_NE(errorOf("kind = \"departures\"\nthresholds = [0.1]\n[plot]\nscript = \"missing.py\"\n", Exit::usage)
                .find("t.toml:4:"),
            std::string::npos);
  EXPECT_NE(errorOf("kind = \"fig4\n", Exit::input).find("t.toml:1:"), std::string::npos);
}

TEST(Fig4Rings, AnExactSpectrumMeasuresItsOwnTheory) {
  // Fed the exact statistics as if measured, every measured column equals its exact column.
  for (const char* key : {"gjitter:0.3", "bjitter:0.3"}) {
    SCOPED_TRACE(key);
    const JitterModel model = modelOf(key, 256);
    SpectrumStats s = expectedStats(model, 64);
    s.realizations = 100;
    const std::vector<Fig4Ring> rings = fig4Rings(s, model, 0.3);
    ASSERT_EQ(rings.size(), 31u);
    int aliasRings = 0;
    for (const Fig4Ring& r : rings) {
      EXPECT_NEAR(r.varianceMeasured, r.varianceExact, 1e-15);
      EXPECT_GT(r.varianceStderr, 0);
      if (r.aliases == 0) {
        EXPECT_TRUE(std::isnan(r.ratioMeasured));
        continue;
      }
      ++aliasRings;
      EXPECT_NEAR(r.ratioMeasured, r.ratioExactAliases, 1e-15);
      EXPECT_GT(r.ratioStderr, 0);
    }
    EXPECT_EQ(aliasRings, 2);  // radii 16 (the axes) and 23 (16√2); 32 is past the last ring, K/2 − 1 = 31
    if (model.offset == Offset::gaussian) {  // isotropic: the ring mean of φ is φ(16) up to the ring's width
      EXPECT_NEAR(rings[15].ratioExact, offsetCharacteristic(model.offset, 0.3 / 16, 16, 0), 0.01);
    }
    EXPECT_EQ(std::string(fig4Csv(rings, {"x"})).substr(0, 4), "# x\n");
  }
}

}  // namespace
}  // namespace stochspec
