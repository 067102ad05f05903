#include "render/sheet.h"

#include <algorithm>

#include "common/error.h"
#include "io/toml_fields.h"
#include "samplers/sampler_key.h"

namespace stochspec {

bool isSheet(const toml::table& t) { return t.contains("sheet"); }

Sheet loadSheet(const std::string& file, const toml::table& root) {
  Sheet s;
  s.file = file;
  s.name = std::filesystem::path(file).stem().string();
  const toml::table* t = root["sheet"].as_table();
  if (!t) throw Error(Exit::usage, file, long(root.source().begin.line), "[sheet] must be a table");
  TomlFields f(*t, file);
  const std::filesystem::path dir = std::filesystem::path(file).parent_path();
  const std::string scene = f.text("scene", "");
  if (scene.empty()) f.fail("scene", "[sheet] needs 'scene' (a scene file, relative to this file)");
  s.scene = dir / scene;
  s.title = f.text("title", s.name);
  s.strategies = f.array<std::string>("strategies");
  if (s.strategies.empty()) f.fail("strategies", "[sheet] needs a non-empty 'strategies' list");
  for (const std::string& k : s.strategies) {
    try {
      parseSamplerKey(k);
    } catch (const Error& e) {
      f.fail("strategies", e.what());
    }
  }
  for (std::int64_t v : f.array<std::int64_t>("spp")) {
    if (v < 1 || v > 1 << 16) f.fail("spp", "'spp' values must be in [1, 65536]");
    s.spps.push_back(int(v));
  }
  if (s.spps.empty()) f.fail("spp", "[sheet] needs a non-empty 'spp' list");
  s.referenceSpp = int(f.integer("reference_spp", s.referenceSpp));
  if (s.referenceSpp < 1) f.fail("reference_spp", "'reference_spp' must be ≥ 1");
  s.seed = std::uint32_t(f.integer("seed", 1));
  s.costStrategy = f.text("effect_cost_strategy", s.costStrategy);
  const std::string plot = f.text("plot", "");
  if (!plot.empty()) s.plot = dir / plot;
  for (const auto& [key, node] : *t) {
    static const std::vector<std::string> known = {"scene",         "title", "strategies",           "spp",
                                                   "reference_spp", "seed",  "effect_cost_strategy", "plot"};
    if (std::find(known.begin(), known.end(), std::string(key.str())) == known.end())
      f.fail(std::string(key.str()), "unknown key '" + std::string(key.str()) + "' in [sheet]");
  }
  return s;
}

}  // namespace stochspec
