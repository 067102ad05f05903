// Output files appear whole or not at all, and the files of one run appear together or not at all.
//
// Each file is written under a temporary name beside its target (`<target>.tmp-<pid>-<n>`) and renamed. While an
// OutputSet is open (main opens one around every verb), the renames wait for commitOutputs(), so a run that fails
// leaves none of its files, and the files of earlier runs it would have replaced stay as they were. Folders a run
// creates are removed again, if still empty, when it fails. SIGINT, SIGTERM and SIGHUP remove every temporary and
// every such folder, then exit with 128 + the signal (installSignalCleanup).
#pragma once

#include <filesystem>
#include <string>

namespace stochspec {

class AtomicFile {
 public:
  explicit AtomicFile(std::filesystem::path target);  // throws Error(Exit::output) if the folder is unwritable
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;
  ~AtomicFile();  // removes the temporary file unless commit() succeeded

  const std::filesystem::path& tempPath() const { return temp_; }
  // Renames onto the target, or hands the file to the open OutputSet; throws Error(Exit::output).
  void commit();
  // Renames onto the target now, even while an OutputSet is open (checkpoints); throws Error(Exit::output).
  void commitNow();

 private:
  std::filesystem::path target_, temp_;
  bool committed_ = false;
};

// The files of one run (one at a time per process). Closing it without commitOutputs() removes every file it
// holds and the folders it created that are still empty; a commit that fails part way puts back what it replaced.
class OutputSet {
 public:
  OutputSet();
  OutputSet(const OutputSet&) = delete;
  OutputSet& operator=(const OutputSet&) = delete;
  ~OutputSet();
};

// Renames every file of the open set onto its target (nothing without an open set); throws Error(Exit::output)
// after putting back the files it had replaced. The set stays open for what the run writes next.
void commitOutputs();

// Handlers for SIGINT, SIGTERM and SIGHUP (those not ignored, so nohup still works) that remove the temporaries
// and created folders of this process and exit with 128 + signal. Call from main before anything is written.
void installSignalCleanup();

// Writes `text` to `path` atomically.
void writeTextFile(const std::filesystem::path& path, const std::string& text);

// Creates `dir` (and parents) and checks that a file can be created in it; throws Error(Exit::output).
void ensureWritableDir(const std::filesystem::path& dir);

}  // namespace stochspec
