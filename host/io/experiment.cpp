#include "io/experiment.h"

#include <toml++/toml.h>

#include <set>

#include "common/error.h"
#include "io/toml_fields.h"

namespace stochspec {

void validateGrid(long long k, long long realizations) {
  if (k <= 0 || k % 2 != 0 || k > 8192)
    throw Error(Exit::usage, "the frequency grid K must be even and in [2, 8192] (got " + std::to_string(k) + ")");
  if (realizations < 1 || realizations > 100000000)
    throw Error(Exit::usage, "the number of realizations M must be ≥ 1 (got " + std::to_string(realizations) + ")");
}

std::string stemForKey(const std::string& key) {
  std::string stem;
  for (char c : key) stem += (std::isalnum(static_cast<unsigned char>(c)) || c == '.' || c == '-') ? c : '_';
  return stem;
}

Experiment loadExperiment(const std::filesystem::path& path) {
  const std::string file = path.string();
  const toml::table root = parseExperimentFile(file);
  const TomlFields f(root, file);
  Experiment ex;
  ex.file = path;
  ex.name = f.text("name", path.stem().string());
  ex.description = f.text("description", "");
  if (const toml::node* g = root.get("gallery")) {
    if (!g->is_boolean()) throw Error(Exit::usage, file, f.line("gallery"), "'gallery' must be true or false");
    ex.gallery = g->as_boolean()->get();
  }
  const long long k = f.integer("k", 512);
  const long long n = f.integer("n", 256);
  const long long m = f.integer("realizations", 20);
  const long long seed = f.integer("seed", 1);
  try {
    validateGrid(k, 1);
  } catch (const Error& e) {
    throw Error(Exit::usage, file, f.line("k"), e.what());
  }
  try {
    validateGrid(2, m);
  } catch (const Error& e) {
    throw Error(Exit::usage, file, f.line("realizations"), e.what());
  }
  if (seed < 0 || seed > 0xffffffffLL) throw Error(Exit::usage, file, f.line("seed"), "'seed' must be in [0, 2^32)");
  ex.k = int(k);

  const toml::array* runs = root["spectrum"].as_array();
  if (!runs || runs->empty()) throw Error(Exit::usage, file, f.line("spectrum"), "no [[spectrum]] runs");
  std::set<std::string> stems;
  for (const toml::node& node : *runs) {
    const toml::table* t = node.as_table();
    if (!t) throw Error(Exit::usage, file, long(node.source().begin.line), "[[spectrum]] entries must be tables");
    const TomlFields ft(*t, file);
    const toml::node* samplerNode = t->get("sampler");
    if (!samplerNode) throw Error(Exit::usage, file, ft.tableLine(), "[[spectrum]] needs 'sampler'");
    ExperimentRun run;
    try {
      run.sampler.spec = parseSamplerKey(ft.text("sampler", ""));
      run.sampler.n = int(ft.integer("n", n));
      validatePointCount(run.sampler.spec, ft.integer("n", n));
      run.realizations = int(ft.integer("realizations", m));
      validateGrid(k, run.realizations);
    } catch (const Error& e) {
      if (std::string(e.what()).find(file + ":") == 0) throw;
      throw Error(Exit::usage, file, ft.line("sampler"), e.what());
    }
    run.sampler.seed = std::uint32_t(seed);
    run.label = ft.text("label", run.sampler.spec.key);
    run.stem = stemForKey(run.sampler.spec.key);
    if (!stems.insert(run.stem).second)
      throw Error(Exit::usage, file, ft.line("sampler"), "sampler '" + run.sampler.spec.key + "' appears twice");
    ex.runs.push_back(run);
  }
  if (const toml::table* plot = root["plot"].as_table()) {
    const TomlFields p(*plot, file);
    const std::string script = p.text("script", "");
    if (script.empty()) throw Error(Exit::usage, file, p.tableLine(), "[plot] needs 'script'");
    ex.plotScript = path.parent_path() / script;
    if (!std::filesystem::exists(ex.plotScript))
      throw Error(Exit::usage, file, p.line("script"), "plot script not found: " + ex.plotScript.string());
    ex.plotTitle = p.text("title", ex.name);
  }
  return ex;
}

}  // namespace stochspec
