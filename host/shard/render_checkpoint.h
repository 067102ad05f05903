// A render's checkpoint, apart from the renderer (it needs no device) so that the fuzz build reads it as it reads the
// other state files.
#pragma once

#include <filesystem>
#include <nlohmann/json.hpp>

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

}  // namespace stochspec
