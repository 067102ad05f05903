// Shared by the fuzz targets: the loaders take paths, so each input is written to a file of this process first.
#pragma once

#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>

#include "common/error.h"

namespace stochspec::fuzz {

// A file in the temporary folder named by the process id (libFuzzer's -jobs run several processes), removed at
// exit.
class InputFile {
 public:
  explicit InputFile(const std::string& extension)
      : path_(std::filesystem::temp_directory_path() / ("stochspec-fuzz-" + std::to_string(getpid()) + extension)) {}
  ~InputFile() {
    std::error_code ignored;
    std::filesystem::remove(path_, ignored);
  }
  const std::string& write(const std::uint8_t* data, std::size_t size) {
    std::ofstream(path_, std::ios::binary | std::ios::trunc)
        .write(reinterpret_cast<const char*>(data), std::streamsize(size));
    return path_string_ = path_.string();
  }

 private:
  std::filesystem::path path_;
  std::string path_string_;
};

// The documented rejection of bad input is Error; anything else (another exception, a crash, a sanitizer report)
// escapes to libFuzzer as a finding.
template <class Load>
int rejectOnlyWithError(Load&& load) {
  try {
    load();
  } catch (const Error&) {
  }
  return 0;
}

}  // namespace stochspec::fuzz
