#include "io/suite_data.h"

#include <cstdlib>
#include <system_error>

namespace stochspec {

std::filesystem::path suiteDataDir() {
  if (const char* dir = std::getenv("STOCHSPEC_DATA_DIR"); dir != nullptr && *dir != '\0') return dir;
  std::error_code ec;
  const std::filesystem::path exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    const std::filesystem::path installed = exe.parent_path().parent_path() / "share" / "stochspec";
    if (std::filesystem::is_directory(installed / "experiments", ec)) return installed;
  }
  return STOCHSPEC_SOURCE_DIR;
}

}  // namespace stochspec
