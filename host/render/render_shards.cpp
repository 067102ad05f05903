#include "render/render_shards.h"

#include <algorithm>
#include <cstdio>

#include "common/error.h"
#include "io/atomic_file.h"
#include "io/manifest.h"
#include "io/toml_fields.h"
#include "shard/state_file.h"

namespace stochspec {
namespace fs = std::filesystem;

nlohmann::json renderConfig(const Scene& scene, const RenderRequest& r, int referenceSpp) {
  nlohmann::json domains = nlohmann::json::object(), effects = nlohmann::json::object();
  for (const auto& [name, key] : r.domainStrategies) domains[name] = parseSamplerKey(key).key;
  for (const auto& [effect, on] : r.forced) effects[effectName(effect)] = on;
  return {{"scene", scene.file},
          {"scene_fnv1a", fileFingerprint(scene.file)},
          {"width", scene.camera.width},
          {"height", scene.camera.height},
          {"strategy", parseSamplerKey(r.strategy).key},
          {"domains", domains},
          {"effects", effects},
          {"spp", r.spp},
          {"seed", r.seed},
          {"reference_spp", referenceSpp > 0 ? nlohmann::json(referenceSpp) : nlohmann::json(nullptr)}};
}

RenderRequest requestFromConfig(const nlohmann::json& c, const std::string& file) {
  RenderRequest r;
  try {
    r.strategy = c.at("strategy").get<std::string>();
    r.spp = c.at("spp").get<int>();
    r.seed = c.at("seed").get<std::uint32_t>();
    for (const auto& [name, key] : c.at("domains").items()) r.domainStrategies[name] = key.get<std::string>();
    for (const auto& [name, on] : c.at("effects").items()) r.forced[parseEffect(name)] = on.get<bool>();
  } catch (const nlohmann::json::exception& e) {
    throw Error(Exit::input, file + ": not a render configuration: " + e.what());
  } catch (const Error& e) {
    throw Error(Exit::input, file + ": not a render configuration: " + e.what());
  }
  return r;
}

nlohmann::json renderRunManifest(const std::string& kind, const std::string& stem, const nlohmann::json& config,
                                 const ShardSpec& shard, RealizationRange estimates) {
  return {{"kind", kind},
          {"tool", toolJson()},
          {"stem", stem},
          {"config", config},
          {"shard",
           {{"index", shard.index},
            {"count", shard.count},
            {"first", estimates.first},
            {"realizations", estimates.count}}}};
}

void writeRenderShard(const fs::path& dir, const std::string& stem, const RenderShard& s, const PixelStats& stats) {
  StateFile file;
  file.payload = kWelfordImage;
  file.manifest = s.fields;
  file.manifest.update(renderRunManifest("shard", stem, s.config, s.shard, s.estimates));
  file.pixels = stats.values;
  writeStateFile(dir / (shardStem(stem, s.shard) + ".state"), file);
}

bool writeMergedRender(const MergedRun& merged, const fs::path& dir) {
  const nlohmann::json& m = merged.manifest;
  const nlohmann::json& config = m["config"];
  const std::string first = merged.shards.front()["file"];
  const std::string sceneFile = config["scene"].get<std::string>();
  if (!fs::exists(sceneFile)) throw Error(Exit::input, first + ": its scene file " + sceneFile + " is not there");
  if (fileFingerprint(sceneFile) != config["scene_fnv1a"])
    throw Error(Exit::input, sceneFile + ": the scene file changed since its shards rendered it");
  const Scene scene = loadScene(sceneFile);
  const RenderRequest r = requestFromConfig(config, first);
  const RenderSetup setup = makeSetup(scene, r);
  const Image image = merged.image.image();
  const TwinComparison check = compareWithTwin(setup, image, 8);

  nlohmann::json reference = nullptr, mse = nullptr;
  if (!config["reference_spp"].is_null()) {
    const int spp = config["reference_spp"];
    reference = {{"strategy", kReferenceStrategy}, {"spp", spp}, {"file", nullptr}, {"cached", false}};
    std::vector<fs::path> dirs = {dir};
    for (const auto& shard : merged.shards) dirs.push_back(fs::path(shard["file"].get<std::string>()).parent_path());
    for (const fs::path& d : dirs) {
      const fs::path file = referencePath(d, scene, r, spp);
      if (const std::optional<Image> ref = readCachedReference(file, scene)) {
        reference["file"] = file.string(), reference["cached"] = true;
        mse = meanSquaredError(image, *ref);
        break;
      }
    }
    if (mse.is_null()) {
      reference["absent"] = "no cached reference in the output folder's or the shards' folders' reference/";
      std::fprintf(stderr,
                   "stochspec: %s: no cached %d spp reference (render the scene once with --out there), so no "
                   "MSE\n",
                   m["stem"].get<std::string>().c_str(), spp);
    }
  }
  const std::string stem = m["stem"];
  writeRenderImages(dir, stem, image, false);
  double renderMs = 0;
  for (const auto& shard : merged.shards) renderMs += shard["timings"].value("render_ms", 0.0);
  nlohmann::json fields = renderFields(setup, r);
  fields.update({{"render_ms", renderMs},
                 {"render_ms_source", "device timestamps, summed over the shards"},
                 {"reference", reference},
                 {"mse", mse},
                 {"check", checkJson(check, "CPU twin (fp64), 8x8 pixels, of the merged state")},
                 {"outputs", {stem + ".exr", stem + ".png"}},
                 {"shards", merged.shards},
                 {"layout", {{"parts", merged.shards.size()}}}});
  const bool passed = check.passed() && merged.shardsPassed;
  fields["check"]["shards_passed"] = merged.shardsPassed;
  writeJsonFile(dir / (stem + ".json"), provenanceJson(nullptr, fields));
  return passed;
}

nlohmann::json sheetConfig(const Sheet& sheet, const Scene& scene) {
  return {{"sheet", sheet.file},
          {"sheet_fnv1a", fileFingerprint(sheet.file)},
          {"scene", scene.file},
          {"scene_fnv1a", fileFingerprint(scene.file)},
          {"width", scene.camera.width},
          {"height", scene.camera.height},
          {"strategies", sheet.strategies},
          {"spp", sheet.spps},
          {"seed", sheet.seed},
          {"reference_spp", sheet.referenceSpp},
          {"effect_cost_strategy", sheet.costStrategy}};
}

void writeSheetShard(const fs::path& dir, const std::string& stem, const RenderShard& s,
                     const std::vector<double>& values) {
  StateFile file;
  file.payload = kWelfordSheet;
  file.manifest = s.fields;
  file.manifest.update(renderRunManifest("shard", stem, s.config, s.shard, s.estimates));
  file.pixels = values;
  writeStateFile(dir / (shardStem(stem, s.shard) + ".state"), file);
}

MergedSheet writeMergedSheet(const MergedRun& merged, const fs::path& dir) {
  const nlohmann::json& config = merged.manifest["config"];
  const std::string first = merged.shards.front()["file"];
  const std::string sheetFile = config["sheet"];
  if (!fs::exists(sheetFile)) throw Error(Exit::input, first + ": its sheet file " + sheetFile + " is not there");
  if (fileFingerprint(sheetFile) != config["sheet_fnv1a"])
    throw Error(Exit::input, sheetFile + ": the sheet file changed since its shards rendered it");
  const Sheet sheet = loadSheet(sheetFile, parseExperimentFile(sheetFile, "scene"));
  const Scene scene = loadScene(sheet.scene.string());
  if (fileFingerprint(scene.file) != config["scene_fnv1a"])
    throw Error(Exit::input, scene.file + ": the scene file changed since its shards rendered it");
  const int parts = int(merged.shards.size());
  const fs::path out = dir / sheet.name;
  RenderRequest base;
  base.seed = sheet.seed;
  const RenderSetup referenceSetup = makeSetup(scene, referenceRequest(base, sheet.referenceSpp));
  const ReferenceImage ref{merged.images.front().image(),
                           referencePath(out / "renders", scene, base, sheet.referenceSpp, parts), sheet.referenceSpp,
                           false};
  if (!compareWithTwin(referenceSetup, ref.image, 4).passed())
    throw Error(Exit::checkFailed, sheetFile + ": the merged reference image disagrees with its CPU twin");
  ensureWritableDir(ref.file.parent_path());
  writeImageExr(ref.file, ref.image);

  std::vector<std::string> devices;
  for (const nlohmann::json& shard : merged.shards)
    for (const nlohmann::json& d : shard["devices"])
      if (const std::string line = deviceLine(d["device"]);
          std::find(devices.begin(), devices.end(), line) == devices.end())
        devices.push_back(line);
  std::string deviceText;
  for (const std::string& d : devices) deviceText += (deviceText.empty() ? "" : "; ") + d;

  std::vector<SheetRender> renders;
  for (int spp : sheet.spps)
    for (const std::string& key : sheet.strategies) {
      const std::size_t k = renders.size();
      const RenderRequest r{key, spp, {}, {}, sheet.seed};
      const RenderSetup setup = makeSetup(scene, r);
      SheetRender render{merged.images[k + 1].image(), 0, {}, renderFields(setup, r)};
      render.check = compareWithTwin(setup, render.image, 8);
      nlohmann::json shards = nlohmann::json::array();
      for (const nlohmann::json& shard : merged.shards) {
        const double ms = shard["timings"]["renders_ms"][k];
        const RealizationRange range = partRange(spp, shard["index"], parts);
        render.renderMs += ms;
        shards.push_back({{"file", shard["file"]},
                          {"index", shard["index"]},
                          {"first", range.first},
                          {"realizations", range.count},
                          {"render_ms", ms}});
      }
      render.fields["shards"] = shards;
      renders.push_back(std::move(render));
    }
  // What each effect costs: the shards' times of their estimates, summed.
  std::vector<EffectCost> costs;
  for (const nlohmann::json& shard : merged.shards) {
    const nlohmann::json& effects = shard["timings"]["effect_costs"];
    for (std::size_t i = 0; i < effects.size(); ++i) {
      if (costs.size() <= i) costs.push_back({effects[i]["effect"], 0, 0});
      costs[i].msWith += effects[i]["ms_with"].get<double>();
      costs[i].msWithout += effects[i]["ms_without"].get<double>();
    }
  }
  MergedSheet result;
  result.passed = writeSheet(out, nullptr, deviceText, sheet, scene, ref, renders, costs,
                             "device timestamps, summed over the shards", parts) &&
                  merged.shardsPassed;
  result.summary = out / "summary.json";
  result.plot = sheet.plot;
  return result;
}

}  // namespace stochspec
