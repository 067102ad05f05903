#include "render/render_shards.h"

#include <algorithm>
#include <cstdio>

#include "common/error.h"
#include "io/manifest.h"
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

void writeRenderCheckpoint(const fs::path& path, nlohmann::json manifest, const PixelStats& soFar, RenderProgress at,
                           double milliseconds) {
  StateFile file;
  file.payload = kWelfordImage;
  manifest["done"] = {{"rows", at.rows}, {"estimates", at.estimates}};
  manifest["timings"] = {{"render_ms", milliseconds}};
  file.manifest = std::move(manifest);
  file.pixels = soFar.values;
  writeStateFile(path, file, true);
}

RenderResume readRenderCheckpoint(const fs::path& path, const nlohmann::json& want) {
  const std::string name = path.string();
  auto refuse = [&](const std::string& why) { throw Error(Exit::input, name + ": " + why); };
  const StateFile f = readStateFile(path);
  if (f.payload != kWelfordImage) refuse("not a render's checkpoint (it holds " + f.payload + ")");
  checkCheckpointIsOfThisRun(name, f.manifest, want);
  const nlohmann::json& config = want["config"];
  const int width = config["width"], height = config["height"], count = want["shard"]["realizations"];
  RenderResume r;
  const nlohmann::json done = f.manifest.value("done", nlohmann::json());
  const nlohmann::json ms = f.manifest.value("timings", nlohmann::json::object()).value("render_ms", nlohmann::json());
  if (!done.is_object() || !done.value("rows", nlohmann::json()).is_number_integer() ||
      !done.value("estimates", nlohmann::json()).is_number_integer() || !ms.is_number())
    refuse("the checkpoint does not say how far the render got (done.rows, done.estimates, timings.render_ms)");
  const long long rows = done["rows"], estimates = done["estimates"];
  if (rows < 0 || rows >= height || rows % kRenderBandRows != 0 || estimates < 0 || estimates >= count)
    refuse("the checkpoint's place " + done.dump() + " is not one the render of " + std::to_string(height) +
           " rows and " + std::to_string(count) + " estimates passes");
  if (f.pixels.size() != PixelStats::valuesFor(width, height))
    refuse("holds " + std::to_string(f.pixels.size()) + " values, a " + std::to_string(width) + "×" +
           std::to_string(height) + " image has " + std::to_string(PixelStats::valuesFor(width, height)));
  r.at = {int(rows), int(estimates)};
  r.milliseconds = ms;
  r.stats = {width, height, count, f.pixels};
  // Rows past the band in progress have no estimate yet (nor has that band, when none of it is done).
  const long long from = estimates > 0 ? std::min<long long>(height, rows + kRenderBandRows) : rows;
  std::fill(r.stats.values.begin() + std::ptrdiff_t(PixelStats::valuesFor(width, int(from))), r.stats.values.end(),
            0.0);
  return r;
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

}  // namespace stochspec
