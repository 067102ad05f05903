#include "shard/state_file.h"

#include <zlib.h>

#include <bit>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <string>

#include "common/error.h"
#include "io/atomic_file.h"

namespace stochspec {
namespace {

static_assert(std::endian::native == std::endian::little, "state files are little-endian, as this host");
constexpr std::size_t kMagicBytes = sizeof(kStateMagic) - 1;
// Version 1: magic, version, K, count (u64), manifest bytes (u64)
constexpr std::size_t kHeaderBytes = kMagicBytes + 4 + 4 + 8 + 8;
// Version 2: magic, version, payload kind (16 bytes, NUL-padded), reserved u32, manifest bytes (u64), payload bytes
constexpr std::size_t kKindBytes = 16;
constexpr std::size_t kTypedHeaderBytes = kMagicBytes + 4 + kKindBytes + 4 + 8 + 8;

void writeBytes(const std::filesystem::path& path, const std::string& bytes, bool now) {
  AtomicFile out(path);
  std::FILE* f = std::fopen(out.tempPath().c_str(), "wb");
  if (!f) throw Error(Exit::output, "cannot write " + path.string() + ": " + std::strerror(errno));
  const bool wrote = std::fwrite(bytes.data(), 1, bytes.size(), f) == bytes.size();
  if (std::fclose(f) != 0 || !wrote)
    throw Error(Exit::output, "cannot write " + path.string() + ": " + std::strerror(errno));
  if (now)
    out.commitNow();
  else
    out.commit();
}

template <typename T>
void put(std::string& out, T v) {
  char b[sizeof(T)];
  std::memcpy(b, &v, sizeof(T));
  out.append(b, sizeof(T));
}

template <typename T>
T get(const std::string& in, std::size_t at) {
  T v;
  std::memcpy(&v, in.data() + at, sizeof(T));
  return v;
}

}  // namespace

std::uint32_t crc32Of(std::uint32_t start, const void* bytes, std::size_t size) {
  const char* data = static_cast<const char*>(bytes);
  uLong crc = start;
  for (std::size_t done = 0; done < size;) {  // zlib takes uInt lengths
    const uInt step = uInt(std::min<std::size_t>(size - done, 1u << 30));
    crc = crc32(crc, reinterpret_cast<const Bytef*>(data + done), step);
    done += step;
  }
  return std::uint32_t(crc);
}

void writeStateFile(const std::filesystem::path& path, const StateFile& file, bool now) {
  const std::string manifest = file.manifest.dump();
  std::string bytes(kStateMagic, kMagicBytes);
  if (file.payload == kWelfordGrid) {
    const Accumulator& a = file.state;
    if (a.values.size() != 4 * Accumulator::elements(a.k))
      throw Error(Exit::internal, "writeStateFile: the state does not match its grid");
    put(bytes, kStateVersion);
    put(bytes, std::uint32_t(a.k));
    put(bytes, std::uint64_t(a.count));
    put(bytes, std::uint64_t(manifest.size()));
    bytes += manifest;
    bytes.append(reinterpret_cast<const char*>(a.values.data()), a.values.size() * sizeof(double));
  } else if (file.payload == kEstimates || file.payload == kWelfordImage || file.payload == kWelfordSheet) {
    const std::vector<double>& values = file.payload == kEstimates ? file.estimates : file.pixels;
    put(bytes, kStateVersionTyped);
    std::string kind = file.payload;
    kind.resize(kKindBytes, '\0');
    bytes += kind;
    put(bytes, std::uint32_t(0));
    put(bytes, std::uint64_t(manifest.size()));
    put(bytes, std::uint64_t(values.size() * sizeof(double)));
    bytes += manifest;
    bytes.append(reinterpret_cast<const char*>(values.data()), values.size() * sizeof(double));
  } else {
    throw Error(Exit::internal, "writeStateFile: unknown payload " + file.payload);
  }
  put(bytes, crc32Of(0, bytes.data(), bytes.size()));
  writeBytes(path, bytes, now);
}

StateFile readStateFile(const std::filesystem::path& path, bool withState) {
  auto bad = [&](const std::string& why) { return Error(Exit::input, path.string() + ": " + why); };
  // Read in place, piece by piece, the checksum running along: merge reads hundreds of these.
  std::ifstream in(path, std::ios::binary | std::ios::ate);
  if (!in) throw bad(std::string("cannot read: ") + std::strerror(errno));
  const std::uint64_t size = std::uint64_t(in.tellg());
  in.seekg(0);
  std::string head(std::min<std::uint64_t>(size, kHeaderBytes), '\0');
  in.read(head.data(), std::streamsize(head.size()));
  if (head.size() < kMagicBytes || head.compare(0, kMagicBytes, kStateMagic) != 0)
    throw bad("not a stochspec state file (no STOCHSPEC-STATE header)");
  if (size < kHeaderBytes + 4) throw bad("truncated state file (" + std::to_string(size) + " bytes)");
  const auto version = get<std::uint32_t>(head, kMagicBytes);
  if (version != kStateVersion && version != kStateVersionTyped)
    throw bad("state file version " + std::to_string(version) + ", this stochspec reads versions " +
              std::to_string(kStateVersion) + " and " + std::to_string(kStateVersionTyped));
  StateFile file;
  std::uint64_t manifestBytes = 0, valueBytes = 0;
  if (version == kStateVersion) {
    const auto k = get<std::uint32_t>(head, kMagicBytes + 4);
    const auto count = get<std::uint64_t>(head, kMagicBytes + 8);
    manifestBytes = get<std::uint64_t>(head, kMagicBytes + 16);
    if (k < 2 || k > 8192 || k % 2 != 0 || manifestBytes > size)
      throw bad("corrupt state file header (K = " + std::to_string(k) + ")");
    valueBytes = 32 * std::uint64_t(Accumulator::elements(int(k)));
    file.state.k = int(k);
    file.state.count = std::int64_t(count);
  } else {
    if (size < kTypedHeaderBytes + 4) throw bad("truncated state file (" + std::to_string(size) + " bytes)");
    head.resize(kTypedHeaderBytes);
    in.read(head.data() + kHeaderBytes, std::streamsize(kTypedHeaderBytes - kHeaderBytes));
    const std::string kind = head.substr(kMagicBytes + 4, kKindBytes);
    file.payload = kind.substr(0, kind.find('\0'));
    if ((file.payload != kEstimates && file.payload != kWelfordImage && file.payload != kWelfordSheet) ||
        kind.find_first_not_of('\0', file.payload.size()) != std::string::npos)
      throw bad("unknown payload kind in a version 2 state file");
    manifestBytes = get<std::uint64_t>(head, kMagicBytes + 4 + kKindBytes + 4);
    valueBytes = get<std::uint64_t>(head, kMagicBytes + 4 + kKindBytes + 12);
    if (get<std::uint32_t>(head, kMagicBytes + 4 + kKindBytes) != 0 || manifestBytes > size || valueBytes > size ||
        valueBytes % sizeof(double) != 0)
      throw bad("corrupt state file header");
  }
  const std::uint64_t expected = head.size() + manifestBytes + valueBytes + 4;
  if (size != expected)
    throw bad((size < expected ? "truncated state file: " : "state file too long: ") + std::to_string(size) +
              " bytes, the header says " + std::to_string(expected));
  file.values = valueBytes / sizeof(double);
  std::string manifest(manifestBytes, '\0');
  in.read(manifest.data(), std::streamsize(manifest.size()));
  if (withState) {
    std::vector<double>& values = version == kStateVersion     ? file.state.values
                                  : file.payload == kEstimates ? file.estimates
                                                               : file.pixels;
    values.resize(file.values);
    std::uint32_t stored = 0;
    in.read(reinterpret_cast<char*>(values.data()), std::streamsize(valueBytes));
    in.read(reinterpret_cast<char*>(&stored), sizeof stored);
    if (!in) throw bad("cannot read the whole file");
    std::uint32_t crc = crc32Of(0, head.data(), head.size());
    crc = crc32Of(crc, manifest.data(), manifest.size());
    crc = crc32Of(crc, reinterpret_cast<const char*>(values.data()), valueBytes);
    if (crc != stored) throw bad("checksum mismatch: the state file is corrupt");
  }
  if (!in) throw bad("cannot read the whole file");
  try {
    file.manifest = nlohmann::json::parse(manifest);
  } catch (const nlohmann::json::exception& e) {
    throw bad(std::string("manifest is not JSON: ") + e.what());
  }
  return file;
}

}  // namespace stochspec
