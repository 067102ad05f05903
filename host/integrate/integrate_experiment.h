// Integration experiments: the files of Figures 5, 6 and 10 (experiments/fig5.toml, fig6.toml, fig10.toml), the
// tests of Figure 6's disagreements (kind "hypotheses": fig6-hypotheses.toml), or the same fields from
// `stochspec integrate`'s command line.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "integrate/hypotheses.h"
#include "integrate/integrands.h"
#include "samplers/sampler_key.h"

namespace stochspec {

struct IntegrateExperiment {
  std::filesystem::path file;
  std::string name, kind = "convergence", description;
  std::vector<std::string> strategies;
  std::vector<IntegrandFamily> integrands;
  std::vector<int> ns;
  int m = 50, instances = 10;
  std::uint32_t seed = 1;
  IntegrandParams params;
  bool slopes = false, predict = false;
  std::vector<double> betas, sigmas;  // fig10
  std::string referenceStrategy = "poisson";
  std::vector<Hypothesis> hypotheses;  // kind "hypotheses": [[hypothesis]] tables
  std::filesystem::path plotScript;
  std::string plotTitle;
};

// Error(Exit::usage) unless instances and m (≥ 1) are in their bounds and instances × m ≤
// kMaxIntegrationRealizations (common/limits.h): checked before anything is allocated.
void checkIntegrationSize(long long instances, long long m);

// A sampler run after checking the key and N (Error(Exit::usage)).
SamplerRun validatedRun(const std::string& key, int n, std::uint32_t seed);

// Everything that can be checked before the device starts (Error(Exit::usage)).
void validateIntegrateExperiment(const IntegrateExperiment& c);

// Whether `file` parses as TOML with kind = "hypotheses" (what `stochspec run` hands to the integration stage).
bool isHypothesesFile(const std::filesystem::path& file);

// Parses and validates an experiment file: Error(Exit::input) for unreadable or malformed TOML, Error(Exit::usage)
// for bad values.
IntegrateExperiment loadIntegrateExperiment(const std::filesystem::path& file);

}  // namespace stochspec
