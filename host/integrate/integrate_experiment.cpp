#include "integrate/integrate_experiment.h"

#include <toml++/toml.h>

#include "common/error.h"
#include "io/toml_fields.h"

namespace stochspec {

SamplerRun validatedRun(const std::string& key, int n, std::uint32_t seed) {
  SamplerRun run;
  run.spec = parseSamplerKey(key);
  validatePointCount(run.spec, n);
  run.n = n;
  run.seed = seed;
  return run;
}

void validateIntegrateExperiment(const IntegrateExperiment& c) {
  if (c.m < 2) throw Error(Exit::usage, "-m must be ≥ 2 (a variance needs two realizations)");
  if (c.instances < 1) throw Error(Exit::usage, "--instances must be ≥ 1");
  if (c.kind == "fig10") {
    if (c.ns.empty() || c.betas.empty() || c.sigmas.empty())
      throw Error(Exit::usage, "fig10 needs 'n', 'betas' and 'sigmas'");
    for (double b : c.betas)
      for (double s : c.sigmas) validatedRun("ugjitter:" + std::to_string(b) + "," + std::to_string(s), c.ns.at(0), 1);
    validatedRun(c.referenceStrategy, c.ns.at(0), 1);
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
  toml::table root;
  try {
    root = toml::parse_file(file);
  } catch (const toml::parse_error& e) {
    throw Error(Exit::input, file, long(e.source().begin.line), std::string(e.description()));
  } catch (const std::exception& e) {
    throw Error(Exit::input, file + ": " + e.what());
  }
  const TomlFields f(root, file);
  IntegrateExperiment c;
  c.file = path;
  c.name = root["name"].value_or(path.stem().string());
  c.kind = root["kind"].value_or(std::string("convergence"));
  if (c.kind != "convergence" && c.kind != "fig10")
    throw Error(Exit::usage, file, 1, "kind must be 'convergence' or 'fig10' (got '" + c.kind + "')");
  c.description = root["description"].value_or(std::string());
  c.strategies = f.array<std::string>("strategies");
  for (const std::string& s : f.array<std::string>("integrands")) c.integrands.push_back(parseIntegrandFamily(s));
  for (std::int64_t n : f.array<std::int64_t>("n")) c.ns.push_back(int(n));
  c.m = int(root["realizations"].value_or(std::int64_t(50)));
  c.instances = int(root["instances"].value_or(std::int64_t(10)));
  c.seed = std::uint32_t(root["seed"].value_or(std::int64_t(1)));
  c.slopes = root["slopes"].value_or(false);
  c.params.zoneK = root["zone_k"].value_or(c.params.zoneK);
  c.betas = f.array<double>("betas");
  c.sigmas = f.array<double>("sigmas");
  c.referenceStrategy = root["reference"].value_or(c.referenceStrategy);
  if (c.kind == "fig10") c.integrands = {IntegrandFamily::zonePlate};
  if (const toml::table* plot = root["plot"].as_table()) {
    c.plotScript = path.parent_path() / (*plot)["script"].value_or(std::string());
    c.plotTitle = (*plot)["title"].value_or(std::string());
  }
  validateIntegrateExperiment(c);
  return c;
}

}  // namespace stochspec
