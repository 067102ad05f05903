// Render shards (docs/shards.md): `render SCENE --shard i/n` renders estimates [⌊i·spp/n⌋, ⌊(i+1)·spp/n⌋) of every
// pixel and writes their per-pixel Welford state (payload `welford-image`); `stochspec merge` folds the shards and
// writes what one render writes. No device is needed to merge.
#pragma once

#include <filesystem>
#include <nlohmann/json.hpp>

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

// Writes <stem>.exr, .png and .json of a merged render into `dir`: reads the scene file again (Error(Exit::input)
// if its fingerprint changed), checks the merged means against the CPU twin at an 8×8 lattice of pixels, and takes
// the MSE against the cached reference in `dir`/reference/ or the shards' folders' reference/ (reported absent
// when there is none). Returns whether the check and every shard's own check passed.
bool writeMergedRender(const MergedRun& merged, const std::filesystem::path& dir);

}  // namespace stochspec
