// State files and the manifests `stochspec merge` reads from them (host/shard/state_file.cpp, host/shard/merge.cpp),
// an integration's configuration included (integrateConfigFromJson), and an integration's checkpoint as --resume
// reads it (host/shard/integrate_checkpoint.cpp) against a fixed run: `integrate -s jitter --integrand II -n 4 9
// -m 5 --instances 3 --seed 2` at commit "fuzz" (fuzz/corpus/state/integrate-checkpoint.state is its checkpoint),
// a render's checkpoint as --resume reads it (host/shard/render_checkpoint.cpp) against a fixed 8×70 render of 5
// estimates (fuzz/corpus/state/render-checkpoint.state), and a sheet's against a fixed 8×6 sheet shard of a 16
// estimate reference and renders of 3 and 7 (fuzz/corpus/state/render-sheet-checkpoint.state).
#include "fuzz_input.h"
#include "integrate/integrate_experiment.h"
#include "shard/integrate_checkpoint.h"
#include "shard/merge.h"
#include "shard/render_checkpoint.h"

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

nlohmann::json renderRun() {
  return {{"kind", "checkpoint"},
          {"tool", {{"commit", "fuzz"}}},
          {"stem", "tiny-jitter-5spp"},
          {"config", {{"scene", "tiny.toml"}, {"width", 8}, {"height", 70}, {"spp", 5}}},
          {"shard", {{"index", 0}, {"count", 1}, {"first", 0}, {"realizations", 5}}}};
}

nlohmann::json sheetRun() {
  return {{"kind", "checkpoint"},
          {"tool", {{"commit", "fuzz"}}},
          {"stem", "sheet"},
          {"config", {{"sheet", "sheet.toml"}, {"width", 8}, {"height", 6}}},
          {"shard", {{"index", 0}, {"count", 1}, {"first", 0}, {"realizations", 16}}}};
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static stochspec::fuzz::InputFile file(".state");
  static const nlohmann::json want = checkpointRun(), render = renderRun(), sheet = sheetRun();
  const std::string& path = file.write(data, size);
  stochspec::fuzz::rejectOnlyWithError([&] { stochspec::mergeShards({path}); });
  stochspec::fuzz::rejectOnlyWithError([&] { stochspec::readRenderCheckpoint(path, render); });
  stochspec::fuzz::rejectOnlyWithError([&] { stochspec::readSheetCheckpoint(path, sheet, {16, 3, 7}, 0); });
  return stochspec::fuzz::rejectOnlyWithError([&] { stochspec::readIntegrationCheckpoint(path, want); });
}
