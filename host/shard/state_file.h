// The accumulator-state file that shards, checkpoints and merges exchange (docs/shards.md): a versioned header,
// the manifest as JSON (what ran, the configuration that must match to merge, the shard and its realizations),
// the fp64 payload, and a CRC-32 of everything before it. Version 1 holds a spectrum's Welford grid; version 2
// names its payload's kind in the header (`estimates`: integrate's secondary estimates; `welford-image`: a render's
// per-pixel Welford state; `welford-sheet`: a render sheet's shard, one such image per render).
#pragma once

#include <cstdint>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "spectrum/accumulator.h"

namespace stochspec {

inline constexpr char kStateMagic[] = "STOCHSPEC-STATE\n";  // 16 bytes, no terminator in the file
inline constexpr std::uint32_t kStateVersion = 1;           // payload kWelfordGrid, the layout spectrum shards keep
inline constexpr std::uint32_t kStateVersionTyped = 2;      // the payload's kind in the header
inline constexpr char kWelfordGrid[] = "welford-grid";
inline constexpr char kEstimates[] = "estimates";
inline constexpr char kWelfordImage[] = "welford-image";
inline constexpr char kWelfordSheet[] = "welford-sheet";  // a sheet's shard: one welford-image per render

struct StateFile {
  nlohmann::json manifest;
  Accumulator state;                   // kWelfordGrid
  std::string payload = kWelfordGrid;  // the version: kWelfordGrid is written as version 1, the others as 2
  std::vector<double> estimates;       // kEstimates
  std::vector<double> pixels;          // kWelfordImage: render/pixel_stats.h's values; kWelfordSheet: several
  std::uint64_t values = 0;            // fp64 values of the payload in the file (set by readStateFile)
};

// CRC-32 (zlib's, as Python's zlib.crc32) of `size` bytes, continuing from `start` (0 to start): the state
// file's checksum, and the fingerprint of analyzed points that their shards must share.
std::uint32_t crc32Of(std::uint32_t start, const void* data, std::size_t size);

// Written atomically. `now`: renamed at once, not held for the open OutputSet (checkpoints must survive the run
// that writes them being killed).
void writeStateFile(const std::filesystem::path& path, const StateFile& file, bool now = false);

// Throws Error(Exit::input, "<path>: <why>") for a file that is not a whole, intact state file of version 1 or 2
// (payload kind kEstimates, kWelfordImage or kWelfordSheet). Without `withState`, only the header and manifest are read
// (and the size checked, not the checksum): state.values and estimates stay empty.
StateFile readStateFile(const std::filesystem::path& path, bool withState = true);

}  // namespace stochspec
