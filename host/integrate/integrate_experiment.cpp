#include "integrate/integrate_experiment.h"

#include <toml++/toml.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <set>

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

// The baseline must be rows of Figure 6 and every hypothesis must name a variant that can run.
void validateHypotheses(const IntegrateExperiment& c) {
  for (const std::string& s : c.strategies)
    for (IntegrandFamily f : c.integrands)
      if (std::isnan(paperSlope(s, f)))
        throw Error(Exit::usage, "'" + s + "' on " + integrandName(f) + " is not in the paper's Figure 6");
  std::set<std::string> names;
  for (const Hypothesis& h : c.hypotheses) {
    if (h.name.empty() || h.name == "baseline" || !names.insert(h.name).second)
      throw Error(Exit::usage, "hypothesis '" + h.name + "': needs a name, not 'baseline', used once");
    if (!h.sampler.empty() && !h.modifier.empty())
      throw Error(Exit::usage, "hypothesis '" + h.name + "': give 'sampler' or 'modifier', not both");
    if (h.instances > c.instances)
      throw Error(Exit::usage,
                  "hypothesis '" + h.name + "': at most the baseline's " + std::to_string(c.instances) + " instances");
    const std::vector<int>& ns = h.ns.empty() ? c.ns : h.ns;
    if (ns.size() < 3) throw Error(Exit::usage, "hypothesis '" + h.name + "': a slope needs at least three N");
    for (const std::string& s : h.strategies)
      if (std::find(c.strategies.begin(), c.strategies.end(), s) == c.strategies.end())
        throw Error(Exit::usage, "hypothesis '" + h.name + "': '" + s + "' is not one of the strategies");
    for (const std::string& s : h.strategies.empty() ? c.strategies : h.strategies)
      for (int n : ns) validatedRun(variantKey(h, s), n, 1);
  }
}

std::vector<Hypothesis> loadHypotheses(const toml::table& root, const TomlFields& f) {
  if (!f.has("hypothesis")) return {};
  if (!root.get("hypothesis")->is_array_of_tables())
    f.fail("hypothesis", "'hypothesis' must be a list of tables: write [[hypothesis]]");
  std::vector<Hypothesis> out;
  for (const toml::node& node : *root["hypothesis"].as_array()) {
    const TomlFields h(*node.as_table(), f.file(), "[[hypothesis]]");
    h.onlyKeys({"name", "about", "strategies", "sampler", "modifier", "n", "instances", "weighted"});
    Hypothesis x;
    x.name = h.fileName("name", "");
    x.about = h.text("about", x.name);
    x.strategies = h.array<std::string>("strategies");
    x.sampler = h.text("sampler", "");
    x.modifier = h.text("modifier", "");
    for (long long n : h.integers("n", kPointsBound)) x.ns.push_back(int(n));
    x.instances = h.has("instances") ? int(h.integer("instances", 1, kInstancesBound)) : 0;
    x.weighted = h.boolean("weighted", true);
    out.push_back(x);
  }
  return out;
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
  if (c.kind == "hypotheses") validateHypotheses(c);
  if (c.predict)
    for (IntegrandFamily f : c.integrands)
      if (f != IntegrandFamily::trig) throw Error(Exit::usage, "--predict needs --integrand trig (band-limited)");
}

bool isHypothesesFile(const std::filesystem::path& file) {
  const toml::table root = parseExperimentFile(file.string());
  return root["kind"].value<std::string>() == "hypotheses";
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
  else if (c.kind == "hypotheses")
    f.onlyKeys({"name", "kind", "description", "strategies", "integrands", "n", "realizations", "instances", "seed",
                "hypothesis"});
  else
    f.fail("kind", "'kind' must be 'convergence', 'fig10' or 'hypotheses' (got '" + c.kind + "')");
  c.name = f.fileName("name", path.stem().string());
  c.description = f.text("description", "");
  c.strategies = f.array<std::string>("strategies");
  for (const std::string& s : f.array<std::string>("integrands"))
    c.integrands.push_back(f.at("integrands", [&] { return parseIntegrandFamily(s); }));
  for (long long n : f.integers("n", kPointsBound)) c.ns.push_back(int(n));
  c.m = int(f.integer("realizations", c.m, kVarianceRealizationsBound));
  c.instances = int(f.integer("instances", c.instances, kInstancesBound));
  c.seed = std::uint32_t(f.integer("seed", c.seed, kSeedBound));
  c.slopes = f.boolean("slopes", c.kind == "hypotheses");
  c.hypotheses = loadHypotheses(root, f);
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
  f.at(c.kind == "fig10"                               ? "sigmas"
       : c.kind == "hypotheses" && f.has("hypothesis") ? "hypothesis"
                                                       : "strategies",
       [&] { validateIntegrateExperiment(c); });
  return c;
}

}  // namespace stochspec
