// What `stochspec theory` writes besides its manifests: the conventions every output states, the CSVs' comment
// block, Figure 4's EXR and the departure table's markdown report (host/theory/theory_experiment.h computes them).
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "theory/theory_experiment.h"

namespace stochspec {

// σ, x, S, the ratio and the variance as every theory CSV and manifest states them.
extern const char* const kTheoryConventions;

// The paper's equations a Figure 4 of `sampler` compares: gjitter eq 8 (ratio) and 9 (variance), bjitter 10, 11.
struct PaperEquations {
  int ratio = 0, variance = 0;
};
PaperEquations fig4PaperEquations(const std::string& sampler);

// A theory CSV's comment lines: the tool, the experiment, `device`, the command and the conventions.
std::vector<std::string> theoryCsvComments(const TheoryExperiment& ex, const std::string& device);

// fig4.exr: float channels ratio.{exact,paper,measured,exact_aliases} and variance.{exact,paper,measured}, pixel
// (x, y) the ring x + 1 of σ = sigmas[y] (the rings of fig4Rings, σ by σ, K/2 − 1 each). Atomic; Error(Exit::output)
// when it cannot be written.
void writeFig4Exr(const std::filesystem::path& path, const std::vector<Fig4Ring>& rings, int k, int sigmas);

// departures.md: a title, where it came from, and the table.
std::string departuresReport(const std::string& tableMarkdown);

}  // namespace stochspec
