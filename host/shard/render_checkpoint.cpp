#include "shard/render_checkpoint.h"

#include <algorithm>

#include "common/error.h"
#include "shard/merge.h"
#include "shard/state_file.h"

namespace stochspec {
namespace fs = std::filesystem;

namespace {

// Where the render in progress stands, in the manifest of its checkpoint.
void stamp(nlohmann::json& manifest, RenderProgress at, double milliseconds) {
  manifest["done"]["rows"] = at.rows, manifest["done"]["estimates"] = at.estimates;
  manifest["timings"]["render_ms"] = milliseconds;
}

// The render in progress of a checkpoint `f` (its manifest's done and timings.render_ms, the last width × height
// image of its payload, which the caller checked holds it), of `count` estimates; `refuse` throws.
template <class Refuse>
RenderResume renderInProgress(const StateFile& f, int width, int height, int count, const Refuse& refuse) {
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
  const std::size_t size = PixelStats::valuesFor(width, height);
  RenderResume r;
  r.at = {int(rows), int(estimates)};
  r.milliseconds = ms;
  r.stats = {width, height, count, std::vector<double>(f.pixels.end() - std::ptrdiff_t(size), f.pixels.end())};
  // Rows past the band in progress have no estimate yet (nor has that band, when none of it is done).
  const long long from = estimates > 0 ? std::min<long long>(height, rows + kRenderBandRows) : rows;
  std::fill(r.stats.values.begin() + std::ptrdiff_t(PixelStats::valuesFor(width, int(from))), r.stats.values.end(),
            0.0);
  return r;
}

// The checkpoint at `path` of the run `want` describes, holding `payload` (a `what`'s); else Error(Exit::input).
StateFile readCheckpointOf(const fs::path& path, const std::string& payload, const char* what,
                           const nlohmann::json& want) {
  StateFile f = readStateFile(path);
  if (f.payload != payload)
    throw Error(Exit::input, path.string() + ": not a " + what + "'s checkpoint (it holds " + f.payload + ")");
  checkCheckpointIsOfThisRun(path.string(), f.manifest, want);
  return f;
}

}  // namespace

void writeRenderCheckpoint(const fs::path& path, nlohmann::json manifest, const PixelStats& soFar, RenderProgress at,
                           double milliseconds) {
  StateFile file;
  file.payload = kWelfordImage;
  stamp(manifest, at, milliseconds);
  file.manifest = std::move(manifest);
  file.pixels = soFar.values;
  writeStateFile(path, file, true);
}

RenderResume readRenderCheckpoint(const fs::path& path, const nlohmann::json& want) {
  const std::string name = path.string();
  auto refuse = [&](const std::string& why) { throw Error(Exit::input, name + ": " + why); };
  const StateFile f = readCheckpointOf(path, kWelfordImage, "render", want);
  const nlohmann::json& config = want["config"];
  const int width = config["width"], height = config["height"];
  if (f.pixels.size() != PixelStats::valuesFor(width, height))
    refuse("holds " + std::to_string(f.pixels.size()) + " values, a " + std::to_string(width) + "×" +
           std::to_string(height) + " image has " + std::to_string(PixelStats::valuesFor(width, height)));
  return renderInProgress(f, width, height, want["shard"]["realizations"], refuse);
}

void writeSheetCheckpoint(const fs::path& path, nlohmann::json manifest, const SheetDone& done, const PixelStats& soFar,
                          RenderProgress at, double milliseconds) {
  StateFile file;
  file.payload = kWelfordSheet;
  stamp(manifest, at, milliseconds);
  manifest["done"]["parts"] = done.parts;
  manifest["timings"]["parts_ms"] = done.milliseconds;
  file.manifest = std::move(manifest);
  file.pixels = done.values;
  file.pixels.insert(file.pixels.end(), soFar.values.begin(), soFar.values.end());
  writeStateFile(path, file, true);
}

SheetResume readSheetCheckpoint(const fs::path& path, const nlohmann::json& want, const std::vector<int>& estimates,
                                int held) {
  const std::string name = path.string();
  auto refuse = [&](const std::string& why) { throw Error(Exit::input, name + ": " + why); };
  const StateFile f = readCheckpointOf(path, kWelfordSheet, "render sheet", want);
  const nlohmann::json& config = want["config"];
  const int width = config["width"], height = config["height"];
  const nlohmann::json done = f.manifest.value("done", nlohmann::json());
  const nlohmann::json timings = f.manifest.value("timings", nlohmann::json());
  if (!done.is_object() || !done.value("parts", nlohmann::json()).is_number_integer() || !timings.is_object() ||
      !timings.value("parts_ms", nlohmann::json()).is_array())
    refuse("the checkpoint does not say which of the sheet's renders are complete (done.parts, timings.parts_ms)");
  const long long parts = done["parts"];
  if (parts < 0 || parts >= static_cast<long long>(estimates.size()))
    refuse("done.parts " + std::to_string(parts) + " is not before the last of the sheet's " +
           std::to_string(estimates.size()) + " parts (the reference and the renders)");
  SheetResume r;
  r.done.parts = int(parts);
  const std::size_t count = std::size_t(std::max<long long>(0, parts - held));
  const nlohmann::json& ms = timings["parts_ms"];
  if (ms.size() != count || !std::all_of(ms.begin(), ms.end(), [](const nlohmann::json& t) { return t.is_number(); }))
    refuse("timings.parts_ms has not one time for each of the " + std::to_string(count) + " complete parts it holds");
  for (const nlohmann::json& t : ms) r.done.milliseconds.push_back(t.get<double>());
  const std::size_t size = PixelStats::valuesFor(width, height);
  if (f.pixels.size() != (count + 1) * size)
    refuse("holds " + std::to_string(f.pixels.size()) + " values, " + std::to_string(count + 1) + " " +
           std::to_string(width) + "×" + std::to_string(height) + " images have " + std::to_string((count + 1) * size));
  r.done.values.assign(f.pixels.begin(), f.pixels.end() - std::ptrdiff_t(size));
  r.current = renderInProgress(f, width, height, estimates[std::size_t(parts)], refuse);
  return r;
}

}  // namespace stochspec
