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
// magic, version, K, count (u64), manifest bytes (u64)
constexpr std::size_t kHeaderBytes = kMagicBytes + 4 + 4 + 8 + 8;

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

std::uint32_t crcOf(const char* data, std::size_t size) {
  uLong crc = crc32(0L, Z_NULL, 0);
  for (std::size_t done = 0; done < size;) {  // zlib takes uInt lengths
    const uInt step = uInt(std::min<std::size_t>(size - done, 1u << 30));
    crc = crc32(crc, reinterpret_cast<const Bytef*>(data + done), step);
    done += step;
  }
  return std::uint32_t(crc);
}

}  // namespace

void writeStateFile(const std::filesystem::path& path, const StateFile& file, bool now) {
  const std::string manifest = file.manifest.dump();
  const Accumulator& a = file.state;
  if (a.values.size() != 4 * Accumulator::elements(a.k))
    throw Error(Exit::internal, "writeStateFile: the state does not match its grid");
  std::string bytes(kStateMagic, kMagicBytes);
  put(bytes, kStateVersion);
  put(bytes, std::uint32_t(a.k));
  put(bytes, std::uint64_t(a.count));
  put(bytes, std::uint64_t(manifest.size()));
  bytes += manifest;
  bytes.append(reinterpret_cast<const char*>(a.values.data()), a.values.size() * sizeof(double));
  put(bytes, crcOf(bytes.data(), bytes.size()));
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

StateFile readStateFile(const std::filesystem::path& path) {
  auto bad = [&](const std::string& why) { return Error(Exit::input, path.string() + ": " + why); };
  std::ifstream in(path, std::ios::binary);
  if (!in) throw bad(std::string("cannot read: ") + std::strerror(errno));
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (bytes.size() < kMagicBytes || bytes.compare(0, kMagicBytes, kStateMagic) != 0)
    throw bad("not a stochspec state file (no STOCHSPEC-STATE header)");
  if (bytes.size() < kHeaderBytes + 4) throw bad("truncated state file (" + std::to_string(bytes.size()) + " bytes)");
  const auto version = get<std::uint32_t>(bytes, kMagicBytes);
  if (version != kStateVersion)
    throw bad("state file version " + std::to_string(version) + ", this stochspec reads version " +
              std::to_string(kStateVersion));
  const auto k = get<std::uint32_t>(bytes, kMagicBytes + 4);
  const auto count = get<std::uint64_t>(bytes, kMagicBytes + 8);
  const auto manifestBytes = get<std::uint64_t>(bytes, kMagicBytes + 16);
  if (k < 2 || k > 8192 || k % 2 != 0 || manifestBytes > bytes.size())
    throw bad("corrupt state file header (K = " + std::to_string(k) + ")");
  const std::uint64_t expected = kHeaderBytes + manifestBytes + 32 * std::uint64_t(Accumulator::elements(int(k))) + 4;
  if (bytes.size() != expected)
    throw bad((bytes.size() < expected ? "truncated state file: " : "state file too long: ") +
              std::to_string(bytes.size()) + " bytes, the header says " + std::to_string(expected));
  const std::uint32_t stored = get<std::uint32_t>(bytes, bytes.size() - 4);
  if (crcOf(bytes.data(), bytes.size() - 4) != stored) throw bad("checksum mismatch: the state file is corrupt");
  StateFile file;
  try {
    file.manifest = nlohmann::json::parse(bytes.substr(kHeaderBytes, manifestBytes));
  } catch (const nlohmann::json::exception& e) {
    throw bad(std::string("manifest is not JSON: ") + e.what());
  }
  file.state.k = int(k);
  file.state.count = std::int64_t(count);
  file.state.values.resize(4 * Accumulator::elements(int(k)));
  std::memcpy(file.state.values.data(), bytes.data() + kHeaderBytes + manifestBytes,
              file.state.values.size() * sizeof(double));
  return file;
}

}  // namespace stochspec
