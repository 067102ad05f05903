#include "io/atomic_file.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <string>
#include <utility>

#include "common/error.h"

namespace fs = std::filesystem;

namespace stochspec {
namespace {

// Unique within the process (counter) and across processes (pid), so concurrent writers never share a name.
std::string uniqueSuffix() {
  static std::atomic<unsigned> counter{0};
  return std::to_string(::getpid()) + "-" + std::to_string(counter++);
}

fs::path folderOf(const fs::path& target) {
  const fs::path dir = target.parent_path();
  return dir.empty() ? fs::path(".") : dir;
}

[[noreturn]] void cannotWriteTo(const fs::path& dir, int err) {
  throw Error(Exit::output, "cannot write to " + dir.string() + ": " + std::strerror(err));
}

}  // namespace

AtomicFile::AtomicFile(fs::path target) : target_(std::move(target)) {
  const fs::path dir = folderOf(target_);
  struct stat st {};
  if (::stat(dir.c_str(), &st) != 0) cannotWriteTo(dir, errno);
  if (!S_ISDIR(st.st_mode)) cannotWriteTo(dir, ENOTDIR);
  if (::access(dir.c_str(), W_OK | X_OK) != 0) cannotWriteTo(dir, errno);
  temp_ = target_;
  temp_ += ".tmp-" + uniqueSuffix();
}

AtomicFile::~AtomicFile() {
  if (committed_) return;
  std::error_code ignored;  // a destructor must not throw; a leftover temp name is harmless
  fs::remove(temp_, ignored);
}

void AtomicFile::commit() {
  std::error_code ec;
  fs::rename(temp_, target_, ec);
  if (ec) throw Error(Exit::output, "cannot write " + target_.string() + ": " + ec.message());
  committed_ = true;
}

void writeTextFile(const fs::path& path, const std::string& text) {
  AtomicFile file(path);
  std::FILE* f = std::fopen(file.tempPath().c_str(), "wb");
  if (!f) cannotWriteTo(folderOf(path), errno);
  const bool wrote = std::fwrite(text.data(), 1, text.size(), f) == text.size();
  const int writeErr = errno;
  // fclose flushes: its failure (e.g. a full disk) is a write failure too.
  if (std::fclose(f) != 0 || !wrote)
    throw Error(Exit::output, "cannot write " + path.string() + ": " + std::strerror(wrote ? errno : writeErr));
  file.commit();
}

void ensureWritableDir(const fs::path& dir) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw Error(Exit::output, "cannot create " + dir.string() + ": " + ec.message());
  // access() says yes to root even on a read-only mount; creating a file is the real test.
  const fs::path probe = dir / (".stochspec-probe-" + uniqueSuffix());
  const int fd = ::open(probe.c_str(), O_WRONLY | O_CREAT | O_EXCL, 0600);
  if (fd < 0) cannotWriteTo(dir, errno);
  ::close(fd);
  ::unlink(probe.c_str());
}

}  // namespace stochspec
