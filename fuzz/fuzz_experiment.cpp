// `stochspec run` experiment files (host/io/experiment.cpp).
#include "fuzz_input.h"
#include "io/experiment.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static stochspec::fuzz::InputFile file(".toml");
  const std::string& path = file.write(data, size);
  return stochspec::fuzz::rejectOnlyWithError([&] { stochspec::loadExperiment(path); });
}
