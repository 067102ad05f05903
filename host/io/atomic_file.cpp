#include "io/atomic_file.h"

#include <fcntl.h>
#include <pthread.h>
#include <signal.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <string>
#include <utility>
#include <vector>

#include "common/error.h"

namespace fs = std::filesystem;

namespace stochspec {
namespace {

constexpr int kCleanupSignals[] = {SIGINT, SIGTERM, SIGHUP};

struct Staged {
  std::string temp, target;
};

// What this process has on disk that no run has finished. Only the main thread writes files and changes it, with
// the cleanup signals blocked (SignalsHeld), and the handler runs only on the main thread, so it never sees it
// half changed. Never destroyed, so a signal during exit finds it intact.
struct InFlight {
  std::vector<std::string> temps;  // every temporary file that may exist now
  std::vector<std::string> dirs;   // folders the open set created, outermost first
  std::vector<Staged> staged;      // files of the open set, in the order written
  bool open = false;
};
InFlight& inFlight = *new InFlight;
pthread_t mainThread;

class SignalsHeld {
 public:
  SignalsHeld() {
    sigset_t set;
    sigemptyset(&set);
    for (int sig : kCleanupSignals) sigaddset(&set, sig);
    pthread_sigmask(SIG_BLOCK, &set, &old_);
  }
  ~SignalsHeld() { pthread_sigmask(SIG_SETMASK, &old_, nullptr); }
  SignalsHeld(const SignalsHeld&) = delete;
  SignalsHeld& operator=(const SignalsHeld&) = delete;

 private:
  sigset_t old_;
};

void track(const std::string& temp) {
  SignalsHeld held;
  inFlight.temps.push_back(temp);
}

void untrack(const std::string& temp) {
  SignalsHeld held;
  auto& t = inFlight.temps;
  const auto it = std::find(t.rbegin(), t.rend(), temp);
  if (it != t.rend()) t.erase(std::next(it).base());
}

// Async-signal-safe: unlink and rmdir over the registry only.
void removeInFlight() {
  for (const std::string& t : inFlight.temps) ::unlink(t.c_str());
  for (auto d = inFlight.dirs.rbegin(); d != inFlight.dirs.rend(); ++d) ::rmdir(d->c_str());
}

void onSignal(int sig) {
  // Another thread (the driver's, the CPU reference's) hands the signal to the main thread, which writes every
  // file: once the handler runs there, no new temporary can appear behind it.
  if (!pthread_equal(pthread_self(), mainThread)) {
    pthread_kill(mainThread, sig);
    return;
  }
  removeInFlight();
  const char* msg = sig == SIGINT    ? "stochspec: interrupted (SIGINT); unfinished outputs removed\n"
                    : sig == SIGTERM ? "stochspec: interrupted (SIGTERM); unfinished outputs removed\n"
                                     : "stochspec: interrupted (SIGHUP); unfinished outputs removed\n";
  [[maybe_unused]] const ssize_t ignored = ::write(STDERR_FILENO, msg, std::strlen(msg));
  _exit(128 + sig);
}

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
  track(temp_);
}

AtomicFile::~AtomicFile() {
  if (committed_) return;
  ::unlink(temp_.c_str());  // a destructor must not throw; there may be no file yet
  untrack(temp_);
}

void AtomicFile::commit() {
  if (inFlight.open) {
    // A folder in the target's place fails now, as the rename would, not after the rest of the run.
    struct stat st {};
    if (::lstat(target_.c_str(), &st) == 0 && S_ISDIR(st.st_mode))
      throw Error(Exit::output, "cannot write " + target_.string() + ": " + std::strerror(EISDIR));
    SignalsHeld held;
    inFlight.staged.push_back({temp_, target_});
    committed_ = true;
    return;
  }
  commitNow();
}

void AtomicFile::commitNow() {
  std::error_code ec;
  fs::rename(temp_, target_, ec);
  if (ec) throw Error(Exit::output, "cannot write " + target_.string() + ": " + ec.message());
  untrack(temp_);
  committed_ = true;
}

OutputSet::OutputSet() {
  if (inFlight.open) throw Error(Exit::internal, "an output set is already open");
  inFlight.open = true;
}

OutputSet::~OutputSet() {
  SignalsHeld held;
  removeInFlight();  // only the set's temporaries remain: every AtomicFile is gone by now
  inFlight = InFlight{};
}

void commitOutputs() {
  // Held throughout: a signal part way would find some files replaced and others not. It waits for the set.
  SignalsHeld held;
  auto& staged = inFlight.staged;
  std::vector<std::string> kept(staged.size());  // the file each rename replaced, to put back on failure
  for (std::size_t i = 0; i < staged.size(); ++i) {
    const Staged& s = staged[i];
    struct stat st {};
    const bool replaces = ::lstat(s.target.c_str(), &st) == 0 && !S_ISDIR(st.st_mode);
    int err = 0;
    if (replaces) {
      // A hard link keeps the old file in place while it is replaced; without links, move it aside.
      kept[i] = s.target + ".tmp-" + uniqueSuffix();
      if (::link(s.target.c_str(), kept[i].c_str()) != 0 && ::rename(s.target.c_str(), kept[i].c_str()) != 0) {
        err = errno;
        kept[i].clear();
      }
    }
    if (err == 0 && ::rename(s.temp.c_str(), s.target.c_str()) != 0) err = errno;
    if (err != 0) {
      for (std::size_t j = i + 1; j-- > 0;) {  // newest first: a target written twice ends as it was
        if (!kept[j].empty())
          ::rename(kept[j].c_str(), staged[j].target.c_str());
        else if (j < i)
          ::unlink(staged[j].target.c_str());
      }
      throw Error(Exit::output, "cannot write " + s.target + ": " + std::strerror(err));  // ~OutputSet removes the rest
    }
  }
  for (const std::string& k : kept)
    if (!k.empty()) ::unlink(k.c_str());
  for (const Staged& s : staged) {
    auto& t = inFlight.temps;
    t.erase(std::remove(t.begin(), t.end(), s.temp), t.end());
  }
  staged.clear();
  inFlight.dirs.clear();  // they hold this run's files now
}

void installSignalCleanup() {
  mainThread = pthread_self();
  struct sigaction action {};
  action.sa_handler = onSignal;
  sigemptyset(&action.sa_mask);
  for (int sig : kCleanupSignals) sigaddset(&action.sa_mask, sig);
  action.sa_flags = SA_RESTART;  // other threads return from the handler; their system calls go on
  for (int sig : kCleanupSignals) {
    struct sigaction old {};
    if (::sigaction(sig, nullptr, &old) == 0 && old.sa_handler != SIG_IGN) ::sigaction(sig, &action, nullptr);
  }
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
  if (inFlight.open) {
    // Registered before they exist, so that a failure or a signal part way removes what was made.
    std::vector<std::string> missing;
    for (fs::path p = dir; !p.empty() && !fs::exists(p, ec); p = p.parent_path()) missing.push_back(p.string());
    SignalsHeld held;
    inFlight.dirs.insert(inFlight.dirs.end(), missing.rbegin(), missing.rend());
  }
  fs::create_directories(dir, ec);
  if (ec) throw Error(Exit::output, "cannot create " + dir.string() + ": " + ec.message());
  // access() says yes to root even on a read-only mount; creating a file is the real test.
  const std::string probe = (dir / (".stochspec-probe-" + uniqueSuffix())).string();
  track(probe);
  const int fd = ::open(probe.c_str(), O_WRONLY | O_CREAT | O_EXCL, 0600);
  const int openErr = errno;
  if (fd >= 0) ::close(fd);
  ::unlink(probe.c_str());
  untrack(probe);
  if (fd < 0) cannotWriteTo(dir, openErr);
}

}  // namespace stochspec
