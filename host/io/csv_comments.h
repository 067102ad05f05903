// The '# line' comment block that opens every CSV the suite writes. Header-only: the parsers' fuzz build, which
// links no manifest code, writes theory CSVs too.
#pragma once

#include <string>
#include <vector>

namespace stochspec {

// One '# ' line per entry; newlines inside an entry become spaces, so one comment stays one line.
inline std::string csvComments(const std::vector<std::string>& lines) {
  std::string text;
  for (std::string line : lines) {
    for (char& ch : line)
      if (ch == '\n' || ch == '\r') ch = ' ';
    text += "# " + line + "\n";
  }
  return text;
}

}  // namespace stochspec
