// A render's and a render sheet's checkpoints, apart from the renderer (they need no device) so that the fuzz build
// reads them as it reads the other state files.
#pragma once

#include <filesystem>
#include <nlohmann/json.hpp>
#include <vector>

#include "render/pixel_stats.h"

namespace stochspec {

// A render's checkpoint (docs/shards.md, "Checkpoints and --resume"): a version 2 state file (payload welford-image)
// of kind `checkpoint`, `manifest` (renderRunManifest's) with `done` (where it stands: RenderProgress) and
// `timings.render_ms`, the image's state so far as payload. Written at once (it must survive the run being killed).
void writeRenderCheckpoint(const std::filesystem::path& path, nlohmann::json manifest, const PixelStats& soFar,
                           RenderProgress at, double milliseconds);
// Reads a checkpoint and checks it against `want` (renderRunManifest's of this run): Error(Exit::input) naming the
// file unless it is a whole state file of payload welford-image, of want's kind, configuration, shard and commit,
// whose `done` is a place the render passes (a band boundary before the last row, fewer estimates than the range)
// and whose payload is a width × height image. The values past `done` are cleared.
RenderResume readRenderCheckpoint(const std::filesystem::path& path, const nlohmann::json& want);

// A sheet (or sheet shard) renders a sequence of parts, the reference's estimates then every render's in the
// sheet's order. What of it is complete: `parts` of them, of which the checkpoint holds those from `held` on (a
// plain sheet's reference is in its cache, not held), their per-pixel states end to end and their device times.
// Held: the parts in [held, parts).
struct SheetDone {
  int parts = 0;
  std::vector<double> values, milliseconds;
};
// A sheet's checkpoint: a version 2 state file (payload welford-sheet) of kind `checkpoint`, as a render's, its
// `done` with `parts` too and its `timings` with `parts_ms` (the held parts' times); the held parts' states then
// that of the part in progress (`soFar`, at `at`, `milliseconds` so far) as payload.
void writeSheetCheckpoint(const std::filesystem::path& path, nlohmann::json manifest, const SheetDone& done,
                          const PixelStats& soFar, RenderProgress at, double milliseconds);
struct SheetResume {
  SheetDone done;
  RenderResume current;  // the part in progress
};
// Reads a sheet's checkpoint and checks it against `want` as readRenderCheckpoint does, `estimates` the count of
// every part of the sequence and `held` the first one held: Error(Exit::input) naming the file unless done.parts
// is before the last part, parts_ms has a time per held part, the payload has their images and one more, and the
// part in progress stands where a render of its estimates passes (its values past there cleared).
SheetResume readSheetCheckpoint(const std::filesystem::path& path, const nlohmann::json& want,
                                const std::vector<int>& estimates, int held);

}  // namespace stochspec
