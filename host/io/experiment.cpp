#include "io/experiment.h"

#include <toml++/toml.h>

#include <set>

#include "common/error.h"

namespace stochspec {
namespace {

long line(const toml::node* node, const toml::table& fallback) {
  return long(node ? node->source().begin.line : fallback.source().begin.line);
}

// Integer field with a default; a present field of the wrong type is an error naming its line.
long long integer(const toml::table& t, const std::string& key, long long fallback, const std::string& file) {
  const toml::node* node = t.get(key);
  if (!node) return fallback;
  if (auto v = node->value<std::int64_t>(); v && node->is_integer()) return *v;
  throw Error(Exit::usage, file, line(node, t), "'" + key + "' must be an integer");
}

std::string text(const toml::table& t, const std::string& key, const std::string& fallback, const std::string& file) {
  const toml::node* node = t.get(key);
  if (!node) return fallback;
  if (auto v = node->value<std::string>()) return *v;
  throw Error(Exit::usage, file, line(node, t), "'" + key + "' must be a string");
}

}  // namespace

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
  toml::table root;
  try {
    root = toml::parse_file(file);
  } catch (const toml::parse_error& e) {
    if (e.source().begin.line == 0)
      throw Error(Exit::input, "cannot read experiment " + file + ": " + std::string(e.description()));
    throw Error(Exit::input, file, long(e.source().begin.line), std::string(e.description()));
  }
  Experiment ex;
  ex.file = path;
  ex.name = text(root, "name", path.stem().string(), file);
  ex.description = text(root, "description", "", file);
  if (const toml::node* g = root.get("gallery")) {
    if (!g->is_boolean()) throw Error(Exit::usage, file, line(g, root), "'gallery' must be true or false");
    ex.gallery = g->as_boolean()->get();
  }
  const long long k = integer(root, "k", 512, file);
  const long long n = integer(root, "n", 256, file);
  const long long m = integer(root, "realizations", 20, file);
  const long long seed = integer(root, "seed", 1, file);
  try {
    validateGrid(k, 1);
  } catch (const Error& e) {
    throw Error(Exit::usage, file, line(root.get("k"), root), e.what());
  }
  try {
    validateGrid(2, m);
  } catch (const Error& e) {
    throw Error(Exit::usage, file, line(root.get("realizations"), root), e.what());
  }
  if (seed < 0 || seed > 0xffffffffLL)
    throw Error(Exit::usage, file, line(root.get("seed"), root), "'seed' must be in [0, 2^32)");
  ex.k = int(k);

  const toml::array* runs = root["spectrum"].as_array();
  if (!runs || runs->empty()) throw Error(Exit::usage, file, line(root.get("spectrum"), root), "no [[spectrum]] runs");
  std::set<std::string> stems;
  for (const toml::node& node : *runs) {
    const toml::table* t = node.as_table();
    if (!t) throw Error(Exit::usage, file, long(node.source().begin.line), "[[spectrum]] entries must be tables");
    const toml::node* samplerNode = t->get("sampler");
    if (!samplerNode) throw Error(Exit::usage, file, line(nullptr, *t), "[[spectrum]] needs 'sampler'");
    ExperimentRun run;
    try {
      run.sampler.spec = parseSamplerKey(text(*t, "sampler", "", file));
      run.sampler.n = int(integer(*t, "n", n, file));
      validatePointCount(run.sampler.spec, integer(*t, "n", n, file));
      run.realizations = int(integer(*t, "realizations", m, file));
      validateGrid(k, run.realizations);
    } catch (const Error& e) {
      if (std::string(e.what()).find(file + ":") == 0) throw;
      throw Error(Exit::usage, file, line(samplerNode, *t), e.what());
    }
    run.sampler.seed = std::uint32_t(seed);
    run.label = text(*t, "label", run.sampler.spec.key, file);
    run.stem = stemForKey(run.sampler.spec.key);
    if (!stems.insert(run.stem).second)
      throw Error(Exit::usage, file, line(samplerNode, *t), "sampler '" + run.sampler.spec.key + "' appears twice");
    ex.runs.push_back(run);
  }
  if (const toml::table* plot = root["plot"].as_table()) {
    const std::string script = text(*plot, "script", "", file);
    if (script.empty()) throw Error(Exit::usage, file, line(nullptr, *plot), "[plot] needs 'script'");
    ex.plotScript = path.parent_path() / script;
    if (!std::filesystem::exists(ex.plotScript))
      throw Error(Exit::usage, file, line(plot->get("script"), *plot),
                  "plot script not found: " + ex.plotScript.string());
    ex.plotTitle = text(*plot, "title", ex.name, file);
  }
  return ex;
}

}  // namespace stochspec
