// State files and the manifests `stochspec merge` reads from them (host/shard/state_file.cpp, host/shard/merge.cpp),
// an integration's configuration included (integrateConfigFromJson).
#include "fuzz_input.h"
#include "shard/merge.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static stochspec::fuzz::InputFile file(".state");
  const std::string& path = file.write(data, size);
  return stochspec::fuzz::rejectOnlyWithError([&] { stochspec::mergeShards({path}); });
}
