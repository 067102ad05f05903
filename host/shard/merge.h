// Merging shard state files: every manifest is read and checked before anything merges, then each run's shards are
// folded in shard order, so the answer never depends on the order the files were named in: a spectrum's Welford
// grids with Chan's update (spectrum/accumulator.h), integrate's estimates concatenated, a render's per-pixel
// Welford images with Chan's update (render/pixel_stats.h).
#pragma once

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "render/pixel_stats.h"
#include "spectrum/accumulator.h"

namespace stochspec {

struct MergedRun {
  nlohmann::json manifest;  // shard 0's (stem, label, config, sampler, ...)
  std::string payload;      // the shards' (state_file.h): kWelfordGrid, kEstimates or kWelfordImage
  Accumulator state;        // kWelfordGrid
  // kEstimates: per block of manifest["estimates"], per integrand, every realization of the run in order
  std::vector<double> estimates;
  // kEstimates with --predict: per (key, N) of the prediction's blocks, the M measured estimates, then the M × terms
  // spectra as (re, im), every realization of [0, M) in order
  std::vector<double> prediction;
  PixelStats image;                                 // kWelfordImage: every estimate of every pixel
  std::vector<PixelStats> images;                   // kWelfordSheet: the reference's, then every render's
  nlohmann::json shards = nlohmann::json::array();  // per shard: file, index, first, realizations, device, check
  bool shardsPassed = true;                         // every shard's own check passed
};

// The first field of configuration `a` that differs in `b`, as "field (a vs b)"; "" when they agree: what merge
// and an integration's --resume name when state files are not of one run.
std::string configDifference(const nlohmann::json& a, const nlohmann::json& b);

// A checkpoint's manifest `got` against `want`, the one this run would write: Error(Exit::input) naming `file`
// unless their kind, configuration (the first field that differs is named), shard and tool.commit agree.
void checkCheckpointIsOfThisRun(const std::string& file, const nlohmann::json& got, const nlohmann::json& want);

// One MergedRun per stem, ordered by stem. Throws Error(Exit::input) naming the file(s) for what does not belong
// together: different payloads, configuration (seed, sampler, N, K, M, precision; an integration's whole
// experiment) or commit, a different split, a missing, duplicated or overlapping shard, a count that does not match
// its range, an integration configuration that is not valid or whose estimates are not the ones it needs;
// readStateFile's errors for the rest.
std::vector<MergedRun> mergeShards(const std::vector<std::filesystem::path>& files);

}  // namespace stochspec
