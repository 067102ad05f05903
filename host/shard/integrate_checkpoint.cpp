#include "shard/integrate_checkpoint.h"

#include <algorithm>

#include "common/error.h"
#include "shard/merge.h"
#include "shard/state_file.h"

namespace stochspec {

void writeIntegrationCheckpoint(const std::filesystem::path& path, nlohmann::json manifest,
                                const CheckpointBlocks& blocks) {
  StateFile file;
  file.payload = kEstimates;
  nlohmann::json list = nlohmann::json::array();
  for (const auto& [key, set] : blocks) {
    list.push_back({{"sampler", key.first}, {"n", key.second}, {"realizations", set->at(0).size()}});
    for (const std::vector<double>& e : *set) file.estimates.insert(file.estimates.end(), e.begin(), e.end());
  }
  manifest["estimates"] = std::move(list);
  file.manifest = std::move(manifest);
  writeStateFile(path, file, true);
}

std::map<EstimateKey, EstimateSet> readIntegrationCheckpoint(const std::filesystem::path& path,
                                                             const nlohmann::json& want) {
  const std::string name = path.string();
  auto refuse = [&](const std::string& why) { throw Error(Exit::input, name + ": " + why); };
  const IntegrateExperiment c = integrateConfigFromJson(want.at("config"));
  const StateFile f = readStateFile(path);
  if (f.payload != kEstimates) refuse("not an integration's checkpoint (it holds " + f.payload + ")");
  const nlohmann::json& got = f.manifest;
  checkCheckpointIsOfThisRun(name, got, want);
  const std::vector<EstimateKey> keys = estimateKeys(c);
  const std::size_t integrands = c.integrands.size();
  const long long range = want["shard"]["realizations"].get<long long>();
  const nlohmann::json blocks = got.value("estimates", nlohmann::json());
  if (!blocks.is_array()) refuse("the checkpoint lists no estimates");
  std::map<EstimateKey, EstimateSet> out;
  std::size_t at = 0;
  for (std::size_t b = 0; b < blocks.size(); ++b) {
    const nlohmann::json& block = blocks[b];
    const bool valid = block.is_object() && block.value("sampler", nlohmann::json()).is_string() &&
                       block.value("n", nlohmann::json()).is_number_integer() &&
                       block.value("realizations", nlohmann::json()).is_number_integer();
    if (!valid) refuse("the checkpoint's estimates entry " + block.dump() + " is not a (sampler, n, realizations)");
    const long long n = block["n"].get<long long>(), count = block["realizations"].get<long long>();
    const auto key = std::find_if(keys.begin(), keys.end(), [&](const EstimateKey& k) {
      return k.first == block["sampler"].get<std::string>() && k.second == n;
    });
    if (key == keys.end() || out.count(*key) > 0 || count < 0 || count > range ||
        (count < range && b + 1 < blocks.size()) ||
        std::size_t(count) > (f.estimates.size() - at) / std::max<std::size_t>(integrands, 1))
      refuse("the checkpoint's estimates do not fit the run (" + block.dump() + ")");
    EstimateSet& set = out[*key];
    for (std::size_t k = 0; k < integrands; ++k, at += std::size_t(count))
      set.emplace_back(f.estimates.begin() + std::ptrdiff_t(at), f.estimates.begin() + std::ptrdiff_t(at) + count);
  }
  if (at != f.estimates.size()) refuse("the checkpoint holds more estimates than its manifest lists");
  return out;
}

}  // namespace stochspec
