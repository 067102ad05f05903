// `--cost-model FILE`: the cost_model object of a bench.json (host/spectrum/cost_model.cpp).
#include "fuzz_input.h"
#include "spectrum/cost_model.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static stochspec::fuzz::InputFile file(".json");
  const std::string& path = file.write(data, size);
  return stochspec::fuzz::rejectOnlyWithError([&] { stochspec::readCostModel(path); });
}
