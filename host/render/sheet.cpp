#include "render/sheet.h"

#include <algorithm>

#include "common/error.h"
#include "common/limits.h"
#include "io/experiment.h"
#include "io/suite_data.h"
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
  TomlFields(root, file, "the sheet file").onlyKeys({"sheet"});
  TomlFields f(*t, file, "[sheet]");
  f.onlyKeys({"scene", "title", "strategies", "spp", "reference_spp", "seed", "effect_cost_strategy", "plot"});
  const std::filesystem::path dir = std::filesystem::path(file).parent_path();
  const std::string scene = f.text("scene", "");
  if (scene.empty())
    f.fail("scene", "[sheet] needs 'scene' (a scene file, relative to this file or to the suite's experiments/)");
  // A copied sheet still finds the suite's scenes (experiments/scenes/…) when none sits next to it.
  std::error_code ec;
  const std::filesystem::path suiteScene = suiteDataDir() / "experiments" / scene;
  s.scene =
      !std::filesystem::exists(dir / scene, ec) && std::filesystem::exists(suiteScene, ec) ? suiteScene : dir / scene;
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
  for (long long v : f.integers("spp", kSppBound)) s.spps.push_back(int(v));
  if (s.spps.empty()) f.fail("spp", "[sheet] needs a non-empty 'spp' list");
  s.referenceSpp = int(f.integer("reference_spp", s.referenceSpp, kSppBound));
  s.seed = std::uint32_t(f.integer("seed", 1, kSeedBound));
  s.costStrategy = f.text("effect_cost_strategy", s.costStrategy);
  f.at("effect_cost_strategy", [&] { parseSamplerKey(s.costStrategy); });
  if (f.has("plot")) {
    const std::string plot = f.text("plot", "");
    s.plot = f.at("plot", [&] { return suitePlotScript(plot); });
  }
  return s;
}

}  // namespace stochspec
