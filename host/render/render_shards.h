// Render shards (docs/shards.md): `render SCENE --shard i/n` renders estimates [⌊i·spp/n⌋, ⌊(i+1)·spp/n⌋) of every
// pixel and writes their per-pixel Welford state (payload `welford-image`); `stochspec merge` folds the shards and
// writes what one render writes. No device is needed to merge.
#pragma once

#include <filesystem>
#include <nlohmann/json.hpp>

#include "render/gpu_render.h"
#include "render/render_files.h"
#include "shard/merge.h"
#include "shard/shard.h"

namespace stochspec {

// What must match to merge: the scene file (path and FNV-1a fingerprint of its text, its size), the strategy,
// the per-domain strategies, the forced effects, spp, seed, and the reference's spp (null: --no-reference).
nlohmann::json renderConfig(const Scene& scene, const RenderRequest& r, int referenceSpp);
// The request a configuration describes; Error(Exit::input) naming `file` when it is not one.
RenderRequest requestFromConfig(const nlohmann::json& config, const std::string& file);

// One shard's manifest: `fields` (the render's manifest fields, its check, timings and devices) with kind, tool,
// stem, config and shard.
struct RenderShard {
  ShardSpec shard;
  RealizationRange estimates;
  nlohmann::json config, fields;
};
void writeRenderShard(const std::filesystem::path& dir, const std::string& stem, const RenderShard& shard,
                      const PixelStats& stats);

// The manifest a render's checkpoint (or shard) names its run by: kind, tool, stem, config and shard (index, count,
// first and realizations: the range of estimates).
nlohmann::json renderRunManifest(const std::string& kind, const std::string& stem, const nlohmann::json& config,
                                 const ShardSpec& shard, RealizationRange estimates);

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

// Writes <stem>.exr, .png and .json of a merged render into `dir`: reads the scene file again (Error(Exit::input)
// if its fingerprint changed), checks the merged means against the CPU twin at an 8×8 lattice of pixels, and takes
// the MSE against the cached reference in `dir`/reference/ or the shards' folders' reference/ (reported absent
// when there is none). Returns whether the check and every shard's own check passed.
bool writeMergedRender(const MergedRun& merged, const std::filesystem::path& dir);

}  // namespace stochspec
