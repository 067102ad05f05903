// The accumulator-state file that shards, checkpoints and merges exchange (docs/shards.md): a versioned header,
// the manifest as JSON (what ran, the configuration that must match to merge, the shard and its realizations),
// the fp64 state, and a CRC-32 of everything before it.
#pragma once

#include <filesystem>
#include <nlohmann/json.hpp>

#include "spectrum/accumulator.h"

namespace stochspec {

inline constexpr char kStateMagic[] = "STOCHSPEC-STATE\n";  // 16 bytes, no terminator in the file
inline constexpr std::uint32_t kStateVersion = 1;

struct StateFile {
  nlohmann::json manifest;
  Accumulator state;
};

// CRC-32 (zlib's, as Python's zlib.crc32) of `size` bytes, continuing from `start` (0 to start): the state
// file's checksum, and the fingerprint of analyzed points that their shards must share.
std::uint32_t crc32Of(std::uint32_t start, const void* data, std::size_t size);

// Written atomically. `now`: renamed at once, not held for the open OutputSet (checkpoints must survive the run
// that writes them being killed).
void writeStateFile(const std::filesystem::path& path, const StateFile& file, bool now = false);

// Throws Error(Exit::input, "<path>: <why>") for a file that is not a whole, intact state file of this version.
// Without `withState`, only the header and manifest are read (and the size checked, not the checksum): state.values
// stays empty.
StateFile readStateFile(const std::filesystem::path& path, bool withState = true);

}  // namespace stochspec
