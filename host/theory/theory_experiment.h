// Theory experiments (TOML files run by `stochspec theory FILE`): the paper's closed forms against exact ones and
// against measurement. `kind` picks what the file describes:
//
//   kind = "fig4"        # Figure 4: |<S'>| : |<S>| on the aliases and N·V over (σ, |ω|), measured on the device
//   sampler = "gjitter"  #   gjitter (eq 8, 9) or bjitter (eq 10, 11); σ comes from `sigmas`
//   n = 256, k = 256, realizations = 256, seed = 1
//   sigmas = [0.0, 0.05, …]
//
//   kind = "fig11"       # Figure 11: box over Gaussian, eq 10 / eq 8 and eq 11 / eq 9, exact and second order
//   n = 256, sigmas = [0.1, …], omega_max = 128.0, samples = 256
//
//   kind = "departures"  # where eq 8–11 depart from the exact forms by more than each threshold
//   thresholds = [0.01, 0.1]
//
//   [plot]               # optional: one of the suite's scripts by name, called as script KIND OUT.png DIR --title T
//   script = "plot_theory"
//   title = "…"
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "spectrum/stats.h"
#include "theory/jitter_theory.h"

namespace stochspec {

struct TheoryExperiment {
  std::filesystem::path file;
  std::string name, kind, description;
  int n = 256, k = 256, realizations = 256;
  std::uint32_t seed = 1;
  std::string sampler;               // fig4: family name (gjitter, bjitter)
  std::vector<double> sigmas;        // fig4, fig11: fractions of the spacing
  std::vector<double> thresholds;    // departures
  double omegaMax = 128;             // fig11
  int samples = 256;                 // fig11: |ω| samples in (0, omega_max]
  std::filesystem::path plotScript;  // empty: no plot
  std::string plotTitle;
};

// Parses and validates everything before any work: Error(Exit::input, file, line, …) for syntax errors,
// Error(Exit::usage, file, line, …) for bad values (unknown kind, key or sampler, σ < 0, N not a square, …).
TheoryExperiment loadTheoryExperiment(const std::filesystem::path& file);

// The sampler key of one fig4 row ("gjitter:0.25").
std::string fig4Key(const TheoryExperiment& ex, double sigma);

// One ring r ≥ 1 of one σ for Figure 4, from a measured spectrum and the exact model of the same sampler.
// Ratio |⟨S'⟩| : |⟨S⟩|: exact |φ(ω)| and the paper's |form(x)| as ring means over all the ring's frequencies (the
// factor the jitter applies there, as in the paper's figure); measured, and exact again, as means over the ring's
// aliases ω ≡ 0 (mod k), ω ≠ 0, the only frequencies where ⟨S⟩ ≠ 0 (NaN when the ring holds none).
// Variance N·V: exact, paper and measured ring means over all the ring's frequencies.
struct Fig4Ring {
  double sigma = 0;
  int radius = 0, count = 0, aliases = 0;
  double ratioExact = 0, ratioPaper = 0, ratioMeasured = 0, ratioExactAliases = 0, ratioStderr = 0;
  double varianceExact = 0, variancePaper = 0, varianceMeasured = 0, varianceStderr = 0;
};
// Standard errors from the measured variance and M: for the ratio √(V/M) per alias (the complex mean's), for
// the variance the ring mean of √(2/(M − 1))·N·V̂ summed over classes of correlated frequencies (see .cpp).
std::vector<Fig4Ring> fig4Rings(const SpectrumStats& measured, const JitterModel& model, double sigma);

// Figure 11 at one (σ, |ω|): Gaussian and box (along an axis, the paper's 1D setting), exact and second order.
struct Fig11Point {
  double sigma = 0, omega = 0, x = 0;  // x = 2π·(σ/k)·|ω|
  double gaussianAmplitude = 0, boxAmplitude = 0, eq8 = 0, eq10 = 0;
  double gaussianVariance = 0, boxVariance = 0, eq9 = 0, eq11 = 0;
  double amplitudeRatioExact() const;  // |box| / |Gaussian|
  double amplitudeRatioPaper() const;  // |eq 10| / |eq 8|
  double varianceRatioExact() const;   // box / Gaussian
  double varianceRatioPaper() const;   // eq 11 / eq 9
};
std::vector<Fig11Point> fig11Points(const TheoryExperiment& ex);

// CSV texts ('#' comment lines, a header, full precision) and the departure table as markdown.
std::string fig4Csv(const std::vector<Fig4Ring>& rings, const std::vector<std::string>& comments);
std::string fig11Csv(const std::vector<Fig11Point>& points, const std::vector<std::string>& comments);
std::string departuresCsv(const std::vector<Departure>& rows, const std::vector<std::string>& comments);
std::string departuresMarkdown(const std::vector<Departure>& rows, const std::vector<double>& thresholds);

}  // namespace stochspec
