// Splitting a run's realizations: shard i of n (and part p of P inside one process) computes a contiguous range
// with the same random streams as a single run.
#pragma once

#include <string>

namespace stochspec {

struct ShardSpec {
  int index = 0, count = 1;
  bool given = false;  // --shard was given (0/1 too: a one-task array still writes its shard)
};

// "i/n" with 0 ≤ i < n ≤ kShardsBound.hi; throws Error(Exit::usage) naming `option`.
ShardSpec parseShard(const std::string& text, const std::string& option);

// Realizations [first, first + count) of part `index` of `parts` over m: [⌊i·m/P⌋, ⌊(i+1)·m/P⌋), so every
// realization belongs to exactly one part and the sizes differ by at most one.
struct RealizationRange {
  int first = 0, count = 0;
};
RealizationRange partRange(int m, int index, int parts);

// "<stem>.shard-<i>-of-<n>": the file stem of a shard's state.
std::string shardStem(const std::string& stem, const ShardSpec& shard);

// "<stem>[.shard-<i>-of-<n>].checkpoint.state": the checkpoint of a run, or of a shard when one is given.
std::string checkpointName(const std::string& stem, const ShardSpec& shard);

}  // namespace stochspec
