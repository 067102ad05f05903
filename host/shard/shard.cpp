#include "shard/shard.h"

#include <cstdint>
#include <regex>

#include "common/error.h"
#include "common/limits.h"

namespace stochspec {

ShardSpec parseShard(const std::string& text, const std::string& option) {
  static const std::regex form("([0-9]{1,9})/([0-9]{1,9})");
  std::smatch m;
  if (!std::regex_match(text, m, form))
    throw Error(Exit::usage, option + ": '" + text + "' is not of the form i/n (shard i of n, 0 ≤ i < n)");
  const long long i = std::stoll(m[1]), n = std::stoll(m[2]);
  if (n < 1 || n > kShardsBound.hi || i >= n)
    throw Error(Exit::usage, option + ": shard " + text + " needs 0 ≤ i < n ≤ " + std::to_string(kShardsBound.hi));
  return {int(i), int(n), true};
}

RealizationRange partRange(int m, int index, int parts) {
  auto at = [&](int i) { return int(std::int64_t(m) * i / parts); };
  return {at(index), at(index + 1) - at(index)};
}

std::string shardStem(const std::string& stem, const ShardSpec& shard) {
  return stem + ".shard-" + std::to_string(shard.index) + "-of-" + std::to_string(shard.count);
}

std::string checkpointName(const std::string& stem, const ShardSpec& shard) {
  return (shard.given ? shardStem(stem, shard) : stem) + ".checkpoint.state";
}

}  // namespace stochspec
