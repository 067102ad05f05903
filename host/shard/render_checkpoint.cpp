#include "shard/render_checkpoint.h"

#include <algorithm>

#include "common/error.h"
#include "shard/merge.h"
#include "shard/state_file.h"

namespace stochspec {
namespace fs = std::filesystem;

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
  const nlohmann::json timings = f.manifest.value("timings", nlohmann::json::object());
  const nlohmann::json ms = timings.is_object() ? timings.value("render_ms", nlohmann::json()) : nlohmann::json();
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

}  // namespace stochspec
