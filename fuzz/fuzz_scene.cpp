// `stochspec render` scene files (host/render/scene.cpp).
#include "fuzz_input.h"
#include "render/scene.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static stochspec::fuzz::InputFile file(".toml");
  const std::string& path = file.write(data, size);
  return stochspec::fuzz::rejectOnlyWithError([&] { stochspec::loadScene(path); });
}
