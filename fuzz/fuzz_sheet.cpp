// `stochspec render` comparison sheets (host/render/sheet.cpp); the scene they name is not read.
#include "fuzz_input.h"
#include "io/toml_fields.h"
#include "render/sheet.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static stochspec::fuzz::InputFile file(".toml");
  const std::string& path = file.write(data, size);
  return stochspec::fuzz::rejectOnlyWithError(
      [&] { stochspec::loadSheet(path, stochspec::parseExperimentFile(path)); });
}
