#include "integrate/integrate_experiment.h"

#include <toml++/toml.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <set>
#include <utility>

#include "common/error.h"
#include "common/limits.h"
#include "integrate/hypotheses.h"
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

[[noreturn]] void badField(const std::string& field, const std::string& why) {
  throw Error(Exit::input, "config." + field + ": " + why);
}

const nlohmann::json& field(const nlohmann::json& j, const std::string& name) {
  if (!j.is_object() || !j.contains(name)) badField(name, "missing");
  return j[name];
}

long long integerField(const nlohmann::json& j, const std::string& name, long long lo, long long hi) {
  const nlohmann::json& v = field(j, name);
  if (!v.is_number_integer() || v.get<long long>() < lo || v.get<long long>() > hi)
    badField(name, "not an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
  return v.get<long long>();
}

std::string textField(const nlohmann::json& j, const std::string& name) {
  const nlohmann::json& v = field(j, name);
  if (!v.is_string()) badField(name, "not a string");
  return v.get<std::string>();
}

bool booleanField(const nlohmann::json& j, const std::string& name) {
  const nlohmann::json& v = field(j, name);
  if (!v.is_boolean()) badField(name, "not true or false");
  return v.get<bool>();
}

const nlohmann::json& arrayField(const nlohmann::json& j, const std::string& name) {
  const nlohmann::json& v = field(j, name);
  if (!v.is_array()) badField(name, "not a list");
  return v;
}

std::vector<std::string> texts(const nlohmann::json& j, const std::string& name) {
  std::vector<std::string> out;
  for (const nlohmann::json& v : arrayField(j, name)) {
    if (!v.is_string()) badField(name, "not a list of strings");
    out.push_back(v.get<std::string>());
  }
  return out;
}

std::vector<int> counts(const nlohmann::json& j, const std::string& name) {
  std::vector<int> out;
  for (const nlohmann::json& v : arrayField(j, name)) {
    if (!v.is_number_integer() || v.get<long long>() < kPointsBound.lo || v.get<long long>() > kPointsBound.hi)
      badField(name, "not a list of point counts");
    out.push_back(int(v.get<long long>()));
  }
  return out;
}

std::vector<double> numbers(const nlohmann::json& j, const std::string& name) {
  std::vector<double> out;
  for (const nlohmann::json& v : arrayField(j, name)) {
    if (!v.is_number() || !std::isfinite(v.get<double>())) badField(name, "not a list of numbers");
    out.push_back(v.get<double>());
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

std::string fig10Key(double beta, double sigma) {
  return canonicalKey(parseSamplerKey("ugjitter:" + keyNumber(beta) + "," + keyNumber(sigma)));
}

std::string hypothesisKey(const Hypothesis& h, const std::string& strategy) {
  return canonicalKey(parseSamplerKey(variantKey(h, strategy)));
}

std::vector<EstimateKey> estimateKeys(const IntegrateExperiment& c) {
  std::vector<EstimateKey> keys;
  std::set<EstimateKey> seen;
  auto add = [&](const std::string& key, int n) {
    if (seen.insert({key, n}).second) keys.emplace_back(key, n);
  };
  if (c.kind == "fig10") {
    for (double beta : c.betas)
      for (double sigma : c.sigmas) add(fig10Key(beta, sigma), c.ns.at(0));
    add(c.referenceStrategy, c.ns.at(0));
    return keys;
  }
  for (const std::string& s : c.strategies)
    for (int n : c.ns) add(s, n);
  if (c.kind == "hypotheses")
    for (const Hypothesis& h : c.hypotheses)
      for (const std::string& s : h.strategies.empty() ? c.strategies : h.strategies)
        for (int n : h.ns.empty() ? c.ns : h.ns) add(hypothesisKey(h, s), n);
  return keys;
}

nlohmann::json integrateConfigJson(const IntegrateExperiment& c) {
  std::vector<std::string> integrands;
  for (IntegrandFamily f : c.integrands) integrands.push_back(integrandName(f));
  nlohmann::json hypotheses = nlohmann::json::array();
  for (const Hypothesis& h : c.hypotheses)
    hypotheses.push_back({{"name", h.name},
                          {"about", h.about},
                          {"strategies", h.strategies},
                          {"sampler", h.sampler},
                          {"modifier", h.modifier},
                          {"n", h.ns},
                          {"instances", h.instances},
                          {"weighted", h.weighted}});
  const std::string script = suitePlotScriptName(c.plotScript);
  return {{"name", c.name},
          {"kind", c.kind},
          {"description", c.description},
          {"strategies", c.strategies},
          {"integrands", integrands},
          {"n", c.ns},
          {"realizations_per_instance", c.m},
          {"instances", c.instances},
          {"seed", c.seed},
          {"zone_k", c.params.zoneK},
          {"slopes", c.slopes},
          {"predict", c.predict},
          {"betas", c.betas},
          {"sigmas", c.sigmas},
          {"reference", c.referenceStrategy},
          {"hypotheses", hypotheses},
          {"plot",
           {{"script", script.empty() ? nlohmann::json(nullptr) : nlohmann::json(script)}, {"title", c.plotTitle}}}};
}

IntegrateExperiment integrateConfigFromJson(const nlohmann::json& j) {
  IntegrateExperiment c;
  c.name = textField(j, "name");
  c.kind = textField(j, "kind");
  c.description = textField(j, "description");
  c.strategies = texts(j, "strategies");
  for (const std::string& name : texts(j, "integrands")) {
    try {
      c.integrands.push_back(parseIntegrandFamily(name));
    } catch (const Error& e) {
      badField("integrands", e.what());
    }
  }
  c.ns = counts(j, "n");
  c.m = int(integerField(j, "realizations_per_instance", kVarianceRealizationsBound.lo, kVarianceRealizationsBound.hi));
  c.instances = int(integerField(j, "instances", kInstancesBound.lo, kInstancesBound.hi));
  c.seed = std::uint32_t(integerField(j, "seed", kSeedBound.lo, kSeedBound.hi));
  const nlohmann::json& zoneK = field(j, "zone_k");
  if (!zoneK.is_number() || !(zoneK.get<double>() >= 0 && zoneK.get<double>() <= 10000))
    badField("zone_k", "not a number in [0, 10000]");
  c.params.zoneK = zoneK.get<double>();
  c.slopes = booleanField(j, "slopes");
  c.predict = booleanField(j, "predict");
  c.betas = numbers(j, "betas");
  c.sigmas = numbers(j, "sigmas");
  c.referenceStrategy = textField(j, "reference");
  for (const nlohmann::json& h : arrayField(j, "hypotheses")) {
    Hypothesis x;
    x.name = textField(h, "name");
    x.about = textField(h, "about");
    x.strategies = texts(h, "strategies");
    x.sampler = textField(h, "sampler");
    x.modifier = textField(h, "modifier");
    x.ns = counts(h, "n");
    x.instances = int(integerField(h, "instances", 0, kInstancesBound.hi));
    x.weighted = booleanField(h, "weighted");
    c.hypotheses.push_back(x);
  }
  c.plotTitle = textField(field(j, "plot"), "title");
  if (const nlohmann::json& script = field(field(j, "plot"), "script"); !script.is_null() && !script.is_string())
    badField("plot.script", "not a script's name or null");
  if (c.kind != "convergence" && c.kind != "fig10" && c.kind != "hypotheses") badField("kind", "unknown kind");
  validateIntegrateExperiment(c);
  return c;
}

}  // namespace stochspec
