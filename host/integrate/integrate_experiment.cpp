#include "integrate/integrate_experiment.h"

#include <toml++/toml.h>

#include <cstdio>

#include "common/error.h"
#include "common/limits.h"
#include "io/experiment.h"
#include "io/toml_fields.h"

namespace stochspec {
namespace {

// A parameter written into a sampler key, to full precision.
std::string keyNumber(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

}  // namespace

void checkIntegrationSize(long long instances, long long m) {
  checked(kInstancesBound, instances);
  checked(kRealizationsBound, m);
  if (instances * m > kMaxIntegrationRealizations)  // < 2^51: no overflow
    throw Error(Exit::usage, "instances × M = " + std::to_string(instances) + " × " + std::to_string(m) +
                                 " realizations, more than the " + showBound(kMaxIntegrationRealizations) +
                                 " one integration run holds");
}

SamplerRun validatedRun(const std::string& key, int n, std::uint32_t seed) {
  SamplerRun run;
  run.spec = parseSamplerKey(key);
  validatePointCount(run.spec, n);
  run.n = n;
  run.seed = seed;
  return run;
}

void validateIntegrateExperiment(const IntegrateExperiment& c) {
  checked(kVarianceRealizationsBound, c.m);  // a variance needs two
  checkIntegrationSize(c.instances, c.m);
  if (c.kind == "fig10") {
    if (c.betas.empty() || c.sigmas.empty()) throw Error(Exit::usage, "fig10 needs 'betas' and 'sigmas'");
    if (c.ns.size() != 1) throw Error(Exit::usage, "fig10 needs 'n', a list of one point count");
    for (double b : c.betas)
      for (double s : c.sigmas) validatedRun("ugjitter:" + keyNumber(b) + "," + keyNumber(s), c.ns[0], 1);
    validatedRun(c.referenceStrategy, c.ns[0], 1);
    return;
  }
  if (c.strategies.empty() || c.ns.empty() || c.integrands.empty())
    throw Error(Exit::usage, "need at least one strategy, one N and one integrand");
  for (const std::string& s : c.strategies)
    for (int n : c.ns) validatedRun(s, n, 1);
  if (c.slopes && c.ns.size() < 3) throw Error(Exit::usage, "a slope needs at least three values of N");
  if (c.predict)
    for (IntegrandFamily f : c.integrands)
      if (f != IntegrandFamily::trig) throw Error(Exit::usage, "--predict needs --integrand trig (band-limited)");
}

IntegrateExperiment loadIntegrateExperiment(const std::filesystem::path& path) {
  const std::string file = path.string();
  const toml::table root = parseExperimentFile(file);
  const TomlFields f(root, file, "the integration experiment");
  IntegrateExperiment c;
  c.file = path;
  c.kind = f.text("kind", c.kind);
  if (c.kind == "convergence")
    f.onlyKeys({"name", "kind", "description", "plot", "strategies", "integrands", "n", "realizations", "instances",
                "seed", "slopes", "zone_k"});
  else if (c.kind == "fig10")
    f.onlyKeys({"name", "kind", "description", "plot", "n", "realizations", "instances", "seed", "zone_k", "betas",
                "sigmas", "reference"});
  else
    f.fail("kind", "'kind' must be 'convergence' or 'fig10' (got '" + c.kind + "')");
  c.name = f.fileName("name", path.stem().string());
  c.description = f.text("description", "");
  c.strategies = f.array<std::string>("strategies");
  for (const std::string& s : f.array<std::string>("integrands"))
    c.integrands.push_back(f.at("integrands", [&] { return parseIntegrandFamily(s); }));
  for (long long n : f.integers("n", kPointsBound)) c.ns.push_back(int(n));
  c.m = int(f.integer("realizations", c.m, kVarianceRealizationsBound));
  c.instances = int(f.integer("instances", c.instances, kInstancesBound));
  c.seed = std::uint32_t(f.integer("seed", c.seed, kSeedBound));
  c.slopes = f.boolean("slopes", false);
  c.params.zoneK = f.number("zone_k", c.params.zoneK, 0, 10000);
  c.betas = f.array<double>("betas");
  c.sigmas = f.array<double>("sigmas");
  c.referenceStrategy = f.text("reference", c.referenceStrategy);
  if (c.kind == "fig10") c.integrands = {IntegrandFamily::zonePlate};
  const PlotChoice plot = loadPlot(f, c.name);
  c.plotScript = plot.script;
  c.plotTitle = plot.title;
  if (c.kind == "fig10" && c.ns.size() != 1) f.fail("n", "fig10 needs 'n', a list of one point count");
  f.at("instances", [&] { checkIntegrationSize(c.instances, c.m); });
  if (c.kind == "fig10") {
    f.at("reference", [&] { validatedRun(c.referenceStrategy, c.ns[0], 1); });
    for (double b : c.betas) f.at("betas", [&] { parseSamplerKey("ugjitter:" + keyNumber(b) + ",0"); });
  }
  f.at(c.kind == "fig10" ? "sigmas" : "strategies", [&] { validateIntegrateExperiment(c); });
  return c;
}

}  // namespace stochspec
