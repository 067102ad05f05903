// State files and the manifests `stochspec merge` reads from them (host/shard/state_file.cpp, host/shard/merge.cpp),
// an integration's configuration included (integrateConfigFromJson), and an integration's checkpoint as --resume
// reads it (host/shard/integrate_checkpoint.cpp) against a fixed run: `integrate -s jitter --integrand II -n 4 9
// -m 5 --instances 3 --seed 2` at commit "fuzz" (fuzz/corpus/state/integrate-checkpoint.state is its checkpoint).
#include "fuzz_input.h"
#include "integrate/integrate_experiment.h"
#include "shard/integrate_checkpoint.h"
#include "shard/merge.h"

namespace {

nlohmann::json checkpointRun() {
  stochspec::IntegrateExperiment c;
  c.name = "integrate";
  c.strategies = {"jitter"};
  c.integrands = {stochspec::IntegrandFamily::constant};
  c.ns = {4, 9};
  c.m = 5;
  c.instances = 3;
  c.seed = 2;
  return {{"kind", "checkpoint"},
          {"tool", {{"commit", "fuzz"}}},
          {"stem", "integrate"},
          {"config", stochspec::integrateConfigJson(c)},
          {"shard", {{"index", 0}, {"count", 1}, {"first", 0}, {"realizations", 15}}}};
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static stochspec::fuzz::InputFile file(".state");
  static const nlohmann::json want = checkpointRun();
  const std::string& path = file.write(data, size);
  stochspec::fuzz::rejectOnlyWithError([&] { stochspec::mergeShards({path}); });
  return stochspec::fuzz::rejectOnlyWithError([&] { stochspec::readIntegrationCheckpoint(path, want); });
}
