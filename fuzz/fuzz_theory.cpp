// `stochspec theory` experiment files (host/theory/theory_experiment.cpp).
#include "fuzz_input.h"
#include "theory/theory_experiment.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static stochspec::fuzz::InputFile file(".toml");
  const std::string& path = file.write(data, size);
  return stochspec::fuzz::rejectOnlyWithError([&] { stochspec::loadTheoryExperiment(path); });
}
