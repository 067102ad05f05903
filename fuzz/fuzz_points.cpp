// Point files (host/io/points_file.cpp). The first byte picks the format: a (automatic, from a .txt: PSA or UTK
// text), u (UTK text), b (UTK .bin), p (PSA), r (raw float32), n (NumPy .npy), c (CSV); upper case also wraps
// coordinates into [0, 1). Any other byte picks by its value.
#include <cctype>
#include <cstring>
#include <iterator>

#include "fuzz_input.h"
#include "io/points_file.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using stochspec::PointFormat;
  if (size == 0) return 0;
  static constexpr char kLetters[] = "aubprnc";
  static constexpr PointFormat kFormats[] = {PointFormat::automatic, PointFormat::utkText, PointFormat::utkBin,
                                             PointFormat::psaText,   PointFormat::raw,     PointFormat::npy,
                                             PointFormat::csv};
  const char* letter = data[0] ? std::strchr(kLetters, std::tolower(data[0])) : nullptr;
  const std::size_t index = letter ? std::size_t(letter - kLetters) : data[0] % std::size(kFormats);
  const bool wrap = letter ? std::isupper(data[0]) : data[0] & 8;
  static stochspec::fuzz::InputFile file(".txt");
  const std::string& path = file.write(data + 1, size - 1);
  return stochspec::fuzz::rejectOnlyWithError([&] {
    stochspec::readPoints(path, kFormats[index], wrap ? stochspec::WrapPolicy::wrap : stochspec::WrapPolicy::reject);
  });
}
