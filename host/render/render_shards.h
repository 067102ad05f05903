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

// The manifest a render's checkpoint (or shard) names its run by: kind, tool, stem, config and shard (index, count,
// first and realizations: the range of estimates).
nlohmann::json renderRunManifest(const std::string& kind, const std::string& stem, const nlohmann::json& config,
                                 const ShardSpec& shard, RealizationRange estimates);

// Writes <stem>.exr, .png and .json of a merged render into `dir`: reads the scene file again (Error(Exit::input)
// if its fingerprint changed), checks the merged means against the CPU twin at an 8×8 lattice of pixels, and takes
// the MSE against the cached reference in `dir`/reference/ or the shards' folders' reference/ (reported absent
// when there is none). Returns whether the check and every shard's own check passed.
bool writeMergedRender(const MergedRun& merged, const std::filesystem::path& dir);

// What must match to merge a sheet's shards: the sheet file and its scene file (paths and FNV-1a fingerprints), the
// image size, the strategies, spps, seed, reference spp and effect-cost strategy.
nlohmann::json sheetConfig(const Sheet& sheet, const Scene& scene);
// A sheet's shard, <stem>.shard-i-of-n.state (payload welford-sheet): `shard.estimates` is the reference's range,
// `shard.fields` holds the reference's and every render's range and check, the timings and the effect costs;
// `values` the reference's per-pixel state, then every render's in the sheet's order.
void writeSheetShard(const std::filesystem::path& dir, const std::string& stem, const RenderShard& shard,
                     const std::vector<double>& values);

// Writes what `render SHEET --split n` writes (n: the shards) into `dir`/<sheet>/, but the plot: reads the sheet
// and scene files again (Error(Exit::input) if either changed), checks the merged reference (4×4 pixels;
// Error(Exit::checkFailed) if it disagrees, as a render's) and every merged render (8×8) against the CPU twin,
// writes the reference's cache under renders/reference/ and writeSheet's files, render times and effect costs
// summed over the shards. Returns whether every check (and every shard's own) passed, the summary.json and the
// sheet's plot script (empty when it has none).
struct MergedSheet {
  bool passed = true;
  std::filesystem::path summary, plot;
};
MergedSheet writeMergedSheet(const MergedRun& merged, const std::filesystem::path& dir);

}  // namespace stochspec
