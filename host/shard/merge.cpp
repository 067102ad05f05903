#include "shard/merge.h"

#include <map>

#include "common/error.h"
#include "shard/shard.h"
#include "shard/state_file.h"

namespace stochspec {
namespace {

struct Loaded {
  std::filesystem::path path;
  std::string file;
  StateFile state;
  int index = 0, count = 0, first = 0, realizations = 0;
};

[[noreturn]] void refuse(const std::string& file, const std::string& why) {
  throw Error(Exit::input, file + ": " + why);
}

// The first field of the configuration that differs, as "field (a vs b)"; "" when they agree.
std::string difference(const nlohmann::json& a, const nlohmann::json& b) {
  for (const auto& [key, value] : a.items())
    if (!b.contains(key) || b[key] != value)
      return key + " (" + value.dump() + " vs " + (b.contains(key) ? b[key].dump() : "none") + ")";
  for (const auto& [key, value] : b.items())
    if (!a.contains(key)) return key + " (none vs " + value.dump() + ")";
  return "";
}

Loaded load(const std::filesystem::path& path) {
  Loaded l;
  l.file = path.string();
  l.state = readStateFile(path, false);  // the state itself is read, and its checksum checked, as it merges
  const nlohmann::json& m = l.state.manifest;
  try {
    if (m.at("kind") != "shard") refuse(l.file, "not a shard (a " + m.at("kind").dump() + " state file)");
    const nlohmann::json& s = m.at("shard");
    l.index = s.at("index"), l.count = s.at("count"), l.first = s.at("first"), l.realizations = s.at("realizations");
    (void)m.at("config").at("realizations").get<int>(), (void)m.at("config").at("k").get<int>();
    (void)m.at("stem").get<std::string>(), (void)m.at("tool").at("commit").get<std::string>();
  } catch (const nlohmann::json::exception& e) {
    refuse(l.file, std::string("manifest lacks a field merge needs: ") + e.what());
  }
  if (l.state.state.count != l.realizations)
    refuse(l.file, "holds " + std::to_string(l.state.state.count) + " realizations, its manifest says " +
                       std::to_string(l.realizations));
  if (l.state.state.k != m["config"]["k"].get<int>()) refuse(l.file, "state grid does not match its manifest's K");
  l.path = path;
  return l;
}

}  // namespace

std::vector<MergedRun> mergeShards(const std::vector<std::filesystem::path>& files) {
  std::map<std::string, std::vector<Loaded>> runs;  // by stem: a fixed order
  for (const auto& f : files) {
    Loaded l = load(f);
    runs[l.state.manifest["stem"].get<std::string>()].push_back(std::move(l));
  }
  // Check everything first: a refusal must not come after some outputs were computed.
  for (auto& [stem, shards] : runs) {
    const Loaded& a = shards.front();
    for (const Loaded& b : shards) {
      const std::string diff = difference(a.state.manifest["config"], b.state.manifest["config"]);
      if (!diff.empty()) refuse(b.file, "configuration differs from " + a.file + ": " + diff);
      const auto ca = a.state.manifest["tool"]["commit"], cb = b.state.manifest["tool"]["commit"];
      if (ca != cb) refuse(b.file, "built from commit " + cb.dump() + ", " + a.file + " from " + ca.dump());
      if (a.state.manifest.value("experiment", nlohmann::json()) !=
          b.state.manifest.value("experiment", nlohmann::json()))
        refuse(b.file, "is of another experiment than " + a.file + " (name, runs or plot differ)");
      if (b.count != a.count)
        refuse(b.file, "shard " + std::to_string(b.index) + "/" + std::to_string(b.count) + " overlaps " + a.file +
                           " (shard " + std::to_string(a.index) + "/" + std::to_string(a.count) +
                           "): shards of different splits");
    }
    std::vector<const Loaded*> byIndex(std::size_t(a.count), nullptr);
    for (const Loaded& b : shards) {
      if (b.index < 0 || b.index >= b.count) refuse(b.file, "shard index out of range");
      if (byIndex[std::size_t(b.index)])
        refuse(b.file, "duplicates shard " + std::to_string(b.index) + "/" + std::to_string(b.count) + " of " +
                           byIndex[std::size_t(b.index)]->file);
      byIndex[std::size_t(b.index)] = &b;
    }
    std::string missing;
    for (int i = 0; i < a.count; ++i)
      if (!byIndex[std::size_t(i)]) missing += (missing.empty() ? "" : ", ") + std::to_string(i);
    if (!missing.empty())
      refuse(a.file, "run '" + stem + "' is missing shard(s) " + missing + " of " + std::to_string(a.count));
    const int m = a.state.manifest["config"]["realizations"];
    for (int i = 0; i < a.count; ++i) {
      const Loaded& b = *byIndex[std::size_t(i)];
      const RealizationRange r = partRange(m, i, a.count);
      if (b.first != r.first || b.realizations != r.count)
        refuse(b.file, "holds realizations [" + std::to_string(b.first) + ", " +
                           std::to_string(b.first + b.realizations) + "), shard " + std::to_string(i) + "/" +
                           std::to_string(a.count) + " of M = " + std::to_string(m) + " is [" +
                           std::to_string(r.first) + ", " + std::to_string(r.first + r.count) + ")");
    }
  }
  std::vector<MergedRun> merged;
  for (auto& [stem, shards] : runs) {
    std::vector<const Loaded*> byIndex(shards.size());
    for (const Loaded& b : shards) byIndex[std::size_t(b.index)] = &b;
    MergedRun run;
    run.manifest = byIndex.front()->state.manifest;
    run.state.k = byIndex.front()->state.state.k;
    run.state.values.assign(4 * Accumulator::elements(run.state.k), 0.0);
    for (const Loaded* b : byIndex) {
      // One shard's state in memory at a time; a corrupt one still stops the merge before any output.
      const StateFile full = readStateFile(b->path);
      if (full.manifest != b->state.manifest) refuse(b->file, "changed while it was being merged");
      mergeInto(run.state, full.state);
      const nlohmann::json& m = b->state.manifest;
      const bool passed = m.contains("check") && m["check"].value("passed", false);
      run.shardsPassed = run.shardsPassed && passed;
      run.shards.push_back({{"file", b->file},
                            {"index", b->index},
                            {"first", b->first},
                            {"realizations", b->realizations},
                            {"devices", m.value("devices", nlohmann::json::array())},
                            {"timings", m.value("timings", nlohmann::json::object())},
                            {"check_passed", passed}});
    }
    merged.push_back(std::move(run));
  }
  return merged;
}

}  // namespace stochspec
