// An integration's checkpoint (docs/shards.md, "Checkpoints and --resume"): a version 2 state file of kind
// `checkpoint` holding a prefix of what the run computes, every (sampler key, N) finished in the order the run
// asked for them, then the realizations done of the one in progress.
#pragma once

#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <utility>
#include <vector>

#include "integrate/integrate_report.h"

namespace stochspec {

// (key, N) and its estimates of the range's first realizations, per integrand (the same count each).
using CheckpointBlocks = std::vector<std::pair<EstimateKey, const EstimateSet*>>;

// Writes `manifest` (kind, tool, stem, config, shard: the run's) with the blocks' list and their estimates,
// atomically and at once (it must survive the run being killed).
void writeIntegrationCheckpoint(const std::filesystem::path& path, nlohmann::json manifest,
                                const CheckpointBlocks& blocks);

// Reads a checkpoint and checks it against `want`, the manifest this run would write: Error(Exit::input) naming
// the file unless it is a whole state file of kind `checkpoint` with want's configuration (the first field that
// differs is named), shard and commit, whose blocks are distinct (key, N) the configuration needs, each of at most
// shard.realizations and all but the last whole, with exactly their estimates in the payload. Returns the
// estimates by (key, N); Error(Exit::input) as integrateConfigFromJson throws for an invalid `want` too.
std::map<EstimateKey, EstimateSet> readIntegrationCheckpoint(const std::filesystem::path& path,
                                                             const nlohmann::json& want);

}  // namespace stochspec
