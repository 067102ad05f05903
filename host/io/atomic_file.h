// Output files appear whole or not at all: write to a temporary name beside the target, rename on commit.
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
  void commit();  // rename onto the target; throws Error(Exit::output)

 private:
  std::filesystem::path target_, temp_;
  bool committed_ = false;
};

// Writes `text` to `path` atomically.
void writeTextFile(const std::filesystem::path& path, const std::string& text);

// Creates `dir` (and parents) and checks that a file can be created in it; throws Error(Exit::output).
void ensureWritableDir(const std::filesystem::path& dir);

}  // namespace stochspec
