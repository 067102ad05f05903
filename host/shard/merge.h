// Merging shard state files: every manifest is read and checked before anything merges, then each run's shards are
// folded in shard order with Chan's update (spectrum/accumulator.h), so the answer never depends on the order the
// files were named in.
#pragma once

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "spectrum/accumulator.h"

namespace stochspec {

struct MergedRun {
  nlohmann::json manifest;  // shard 0's (stem, label, config, sampler, ...)
  Accumulator state;
  nlohmann::json shards = nlohmann::json::array();  // per shard: file, index, first, realizations, device, check
  bool shardsPassed = true;                         // every shard's own check passed
};

// One MergedRun per stem, ordered by stem. Throws Error(Exit::input) naming the file(s) for what does not belong
// together: different configuration (seed, sampler, N, K, M, precision) or commit, a different split, a missing,
// duplicated or overlapping shard, a count that does not match its range; readStateFile's errors for the rest.
std::vector<MergedRun> mergeShards(const std::vector<std::filesystem::path>& files);

}  // namespace stochspec
