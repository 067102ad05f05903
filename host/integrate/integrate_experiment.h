// Integration experiments: the files of Figures 5, 6 and 10 (experiments/fig5.toml, fig6.toml, fig10.toml), the
// tests of Figure 6's disagreements (kind "hypotheses": fig6-hypotheses.toml), or the same fields from
// `stochspec integrate`'s command line.
#pragma once

#include <cstdint>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <utility>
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

using EstimateKey = std::pair<std::string, int>;  // (canonical sampler key, N)

// The canonical key of Figure 10's ugjitter:β,σ, and of hypothesis `h`'s variant of a Figure 6 strategy.
std::string fig10Key(double beta, double sigma);
std::string hypothesisKey(const Hypothesis& h, const std::string& strategy);

// Every (key, N) a run of `c` may estimate, each once, in the order a run asks for them. For kind "hypotheses"
// that is every hypothesis's variant of every strategy: which of them the report uses depends on the baseline's
// slopes, so a shard computes them all.
std::vector<EstimateKey> estimateKeys(const IntegrateExperiment& c);

// Everything a run's reports depend on, for manifests and for the shards that merge must match: the experiment's
// name, kind, description, strategies, integrands, N, M, instances, seed, zone_k, slopes, predict, fig10's grid and
// reference, the hypotheses, and the plot (`script`: a suite script's name or null; `title`).
nlohmann::json integrateConfigJson(const IntegrateExperiment& c);
// The inverse (the plot script left empty: the caller resolves `plot.script` by name when it plots), validated as
// an experiment file is. Throws Error(Exit::input) for a field that is missing or of the wrong type, and
// validateIntegrateExperiment's errors.
IntegrateExperiment integrateConfigFromJson(const nlohmann::json& config);

}  // namespace stochspec
