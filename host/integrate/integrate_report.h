// An integration run in two steps, estimating and reporting, so that merged shards (docs/shards.md) write what
// one run writes: the device (or `stochspec merge`, from the shards' estimates) supplies the secondary estimates
// of every (sampler key, N) the run needs, and the reports (CSV, Markdown, EXR) are computed from them alone.
#pragma once

#include <filesystem>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <utility>
#include <vector>

#include "integrate/integrate_experiment.h"

namespace stochspec {

// estimates[k][r]: integrand c.integrands[k] on realization r of [0, instances·m) (instance ⌊r/m⌋).
using EstimateSet = std::vector<std::vector<double>>;
// The whole run's estimates of (key, N), from the device or from merged shards.
using EstimateSource = std::function<const EstimateSet&(const std::string& key, int n)>;

// instances[k][i]: instance i of integrand c.integrands[k].
std::vector<std::vector<Integrand>> integrandInstances(const IntegrateExperiment& c);

// %.*g
std::string formatG(double v, int digits = 17);

// The comment lines every integration CSV starts with (`device` as io/manifest's deviceLine writes it, or a list of
// them).
std::string integrationCsvHeader(const std::string& device, const IntegrateExperiment& c);

// Writes the reports of kind c.kind into `outDir`, asking `source` for the estimates: convergence: <name>.csv and,
// with slopes, convergence.csv and convergence.md; hypotheses: hypotheses.csv, hypotheses.md, convergence.csv and
// convergence.md; fig10: <name>.csv and <name>.exr. Returns the manifest's "outputs".
nlohmann::json writeIntegrationReports(const IntegrateExperiment& c, const EstimateSource& source,
                                       const std::string& device, const std::filesystem::path& outDir);

}  // namespace stochspec
