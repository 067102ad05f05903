#include "shard/merge.h"

#include <algorithm>
#include <climits>
#include <functional>
#include <map>

#include "common/error.h"
#include "common/limits.h"
#include "integrate/integrate_experiment.h"
#include "shard/shard.h"
#include "shard/state_file.h"

namespace stochspec {
namespace {

struct Loaded {
  std::filesystem::path path;
  std::string file;
  StateFile state;
  int index = 0, count = 0, first = 0, realizations = 0;
  int total = 0;             // realizations of the whole run: M, or an integration's instances × M
  std::size_t segments = 0;  // kEstimates: blocks × integrands, each `realizations` values
  // kEstimates with --predict: the prediction's part of [0, M) (perInstance), its blocks and spectral terms
  bool predicts = false;
  int perInstance = 0, predictedFirst = 0, predicted = 0, terms = 0;
  std::size_t predictedBlocks = 0;
  // Values of a realization of the prediction: its measured estimate and `terms` spectra (re, im).
  std::size_t predictionWidth() const { return 1 + 2 * std::size_t(terms); }
  int width = 0, height = 0;  // kWelfordImage, kWelfordSheet
  // kWelfordSheet: each render's spp and the estimates it holds (the reference's are `total`, `first`, `realizations`)
  std::vector<int> spps;
  std::vector<RealizationRange> renders;
};

[[noreturn]] void refuse(const std::string& file, const std::string& why) {
  throw Error(Exit::input, file + ": " + why);
}

// A render shard's size: its estimates are [0, spp) of every pixel of a width × height image.
void loadRender(Loaded& l, const std::function<int(const nlohmann::json&)>& integer) {
  const nlohmann::json& config = l.state.manifest.at("config");
  l.total = integer(config.at("spp"));
  l.width = integer(config.at("width")), l.height = integer(config.at("height"));
  if (l.total < 1 || l.width < 1 || l.height < 1) refuse(l.file, "spp, width and height must be positive");
  if (l.state.values != PixelStats::valuesFor(l.width, l.height))
    refuse(l.file, "holds " + std::to_string(l.state.values) + " values, a " + std::to_string(l.width) + "×" +
                       std::to_string(l.height) + " image has " +
                       std::to_string(PixelStats::valuesFor(l.width, l.height)));
}

// A sheet shard's size and renders: a width × height image for the reference and for each render (spp by spp, the
// strategies in each), each render's range and device time listed in the sheet's order, the effect costs numbers.
void loadSheet(Loaded& l, const std::function<int(const nlohmann::json&)>& integer) {
  const nlohmann::json& m = l.state.manifest;
  const nlohmann::json& config = m.at("config");
  l.total = integer(config.at("reference_spp"));
  l.width = integer(config.at("width")), l.height = integer(config.at("height"));
  const nlohmann::json &strategies = config.at("strategies"), &spps = config.at("spp");
  if (l.total < 1 || l.width < 1 || l.height < 1 || !strategies.is_array() || !spps.is_array() || strategies.empty() ||
      spps.empty())
    refuse(l.file, "reference spp, width, height, strategies and spps must be positive and not empty");
  const nlohmann::json &renders = m.at("renders"), &timings = m.at("timings");
  const nlohmann::json &ms = timings.at("renders_ms"), &costs = timings.at("effect_costs");
  const std::size_t count = strategies.size() * spps.size();
  if (!renders.is_array() || renders.size() != count || !ms.is_array() || ms.size() != count || !costs.is_array())
    refuse(l.file, "its renders are not the " + std::to_string(count) + " of its sheet");
  for (std::size_t k = 0; k < count; ++k) {
    const nlohmann::json& r = renders[k];
    l.spps.push_back(integer(spps[k / strategies.size()]));
    if (l.spps.back() < 1 || r.at("strategy") != strategies[k % strategies.size()] || r.at("spp") != l.spps.back() ||
        !ms[k].is_number())
      refuse(l.file, "its render " + std::to_string(k) + " is not its sheet's (" + r.dump() + ")");
    l.renders.push_back({integer(r.at("first")), integer(r.at("realizations"))});
  }
  for (const nlohmann::json& c : costs)
    if (!c.at("effect").is_string() || !c.at("ms_with").is_number() || !c.at("ms_without").is_number())
      refuse(l.file, "an effect cost is not an effect and two times (" + c.dump() + ")");
  const std::uint64_t values = PixelStats::valuesFor(l.width, l.height) * (count + 1);
  if (l.state.values != values)
    refuse(l.file, "holds " + std::to_string(l.state.values) + " values, " + std::to_string(count + 1) + " " +
                       std::to_string(l.width) + "×" + std::to_string(l.height) + " images have " +
                       std::to_string(values));
}

Loaded load(const std::filesystem::path& path) {
  Loaded l;
  l.file = path.string();
  // A manifest's integer as an int; a fraction or a number beyond int is refused, not converted.
  auto integer = [&](const nlohmann::json& v) {
    if (!v.is_number_integer() || v.get<long long>() < INT_MIN || v.get<long long>() > INT_MAX)
      refuse(l.file, "manifest field " + v.dump() + " is not an integer");
    return int(v.get<long long>());
  };
  l.state = readStateFile(path, false);  // the state itself is read, and its checksum checked, as it merges
  const nlohmann::json& m = l.state.manifest;
  const bool estimates = l.state.payload == kEstimates;
  try {
    if (m.at("kind") != "shard") refuse(l.file, "not a shard (a " + m.at("kind").dump() + " state file)");
    const nlohmann::json& s = m.at("shard");
    l.index = integer(s.at("index")), l.count = integer(s.at("count")), l.first = integer(s.at("first"));
    l.realizations = integer(s.at("realizations"));
    const nlohmann::json& config = m.at("config");
    if (estimates) {
      const nlohmann::json &instances = config.at("instances"), &perInstance = config.at("realizations_per_instance");
      const auto in = [](const nlohmann::json& v) {
        return v.is_number_integer() && v.get<long long>() >= 1 && v.get<long long>() <= kMaxIntegrationRealizations;
      };
      if (!in(instances) || !in(perInstance) ||
          instances.get<long long>() * perInstance.get<long long>() > kMaxIntegrationRealizations)
        refuse(l.file, "instances × M out of range");
      l.total = int(instances.get<long long>() * perInstance.get<long long>());
      l.segments = m.at("estimates").size() * config.at("integrands").size();
      l.perInstance = int(perInstance.get<long long>());
      l.predicts = m.contains("prediction");
      if (l.predicts) {
        const nlohmann::json& p = m.at("prediction");
        l.predictedFirst = integer(p.at("first")), l.predicted = integer(p.at("realizations"));
        l.terms = integer(p.at("terms")), l.predictedBlocks = p.at("blocks").size();
        if (l.predicted < 0 || l.terms < 0) refuse(l.file, "negative prediction count");
      }
    } else if (l.state.payload == kWelfordImage) {
      loadRender(l, integer);
    } else if (l.state.payload == kWelfordSheet) {
      loadSheet(l, integer);
    } else {
      l.total = integer(config.at("realizations"));
      (void)integer(config.at("k"));
    }
    (void)m.at("stem").get<std::string>(), (void)m.at("tool").at("commit").get<std::string>();
  } catch (const nlohmann::json::exception& e) {
    refuse(l.file, std::string("manifest lacks a field merge needs: ") + e.what());
  }
  if (l.count < 1 || l.count > kShardsBound.hi || l.index < 0 || l.index >= l.count)
    refuse(l.file, "shard " + std::to_string(l.index) + "/" + std::to_string(l.count) + " is out of range");
  if (l.realizations < 0) refuse(l.file, "negative realization count");
  if (estimates) {
    const std::uint64_t predicted =
        std::uint64_t(l.predictedBlocks) * std::uint64_t(l.predicted) * std::uint64_t(l.predictionWidth());
    if (l.state.values != std::uint64_t(l.segments) * std::uint64_t(l.realizations) + predicted)
      refuse(l.file, "holds " + std::to_string(l.state.values) + " estimates, its manifest says " +
                         std::to_string(l.segments) + " series of " + std::to_string(l.realizations) +
                         (l.predicts ? " and " + std::to_string(predicted) + " of the prediction" : ""));
  } else if (l.state.payload != kWelfordImage && l.state.payload != kWelfordSheet) {
    if (l.state.state.count != l.realizations)
      refuse(l.file, "holds " + std::to_string(l.state.state.count) + " realizations, its manifest says " +
                         std::to_string(l.realizations));
    if (l.state.state.k != m["config"]["k"].get<int>()) refuse(l.file, "state grid does not match its manifest's K");
  }
  l.path = path;
  return l;
}

// An integration's shard: its configuration valid, and its estimates the (sampler, N) the run reports from.
void checkIntegration(const Loaded& l) {
  const nlohmann::json& m = l.state.manifest;
  try {
    const IntegrateExperiment c = integrateConfigFromJson(m["config"]);
    nlohmann::json want = nlohmann::json::array();
    for (const auto& [key, n] : estimateKeys(c)) want.push_back({{"sampler", key}, {"n", n}});
    if (m["estimates"] != want) refuse(l.file, "its estimates are not the (sampler, N) its configuration needs");
    if (c.predict != l.predicts)
      refuse(l.file, c.predict ? "holds no prediction, which its configuration asks for (--predict)"
                               : "holds a prediction its configuration does not ask for");
    if (c.predict) {
      nlohmann::json blocks = nlohmann::json::array();
      for (const std::string& key : c.strategies)
        for (int n : c.ns) blocks.push_back({{"sampler", key}, {"n", n}});
      // trigSpectrum's ±ω of each of the prediction integrand's terms (cmd_integrate's predictionIntegrand)
      const auto terms = 2 * makeIntegrand(IntegrandFamily::trig, c.seed, 0, c.params).terms.size();
      if (m["prediction"]["blocks"] != blocks || std::size_t(l.terms) != terms)
        refuse(l.file, "its prediction is not of the (sampler, N) and frequencies its configuration needs");
    }
  } catch (const Error& e) {
    refuse(l.file, std::string("not a valid integration: ") + e.what());
  }
}

}  // namespace

std::string configDifference(const nlohmann::json& a, const nlohmann::json& b) {
  for (const auto& [key, value] : a.items())
    if (!b.contains(key) || b[key] != value)
      return key + " (" + value.dump() + " vs " + (b.contains(key) ? b[key].dump() : "none") + ")";
  for (const auto& [key, value] : b.items())
    if (!a.contains(key)) return key + " (none vs " + value.dump() + ")";
  return "";
}

void checkCheckpointIsOfThisRun(const std::string& file, const nlohmann::json& got, const nlohmann::json& want) {
  auto refuse = [&](const std::string& why) { throw Error(Exit::input, file + ": " + why); };
  if (!got.is_object()) refuse("the checkpoint's manifest is not an object");
  for (const char* field : {"kind", "config", "shard"}) {
    const nlohmann::json value = got.value(field, nlohmann::json());
    if (value == want[field]) continue;
    const std::string diff = value.is_object() && want[field].is_object() ? configDifference(value, want[field])
                                                                          : value.dump() + " vs " + want[field].dump();
    refuse(std::string("the checkpoint is of another run (") + field + ": " + diff +
           ", the checkpoint's vs this run's)");
  }
  const nlohmann::json commit = got.value("tool", nlohmann::json::object()).value("commit", nlohmann::json());
  if (commit != want["tool"]["commit"])
    refuse("the checkpoint was written by commit " + commit.dump() + ", this is " + want["tool"]["commit"].dump());
}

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
      if (b.state.payload != a.state.payload)
        refuse(b.file, "holds " + b.state.payload + ", " + a.file + " " + a.state.payload + ": not one run");
      const std::string diff = configDifference(a.state.manifest["config"], b.state.manifest["config"]);
      if (!diff.empty()) refuse(b.file, "configuration differs from " + a.file + ": " + diff);
      if (a.state.manifest.value("estimates", nlohmann::json()) !=
          b.state.manifest.value("estimates", nlohmann::json()))
        refuse(b.file, "holds the estimates of other (sampler, N) than " + a.file);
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
    if (a.state.payload == kEstimates)
      for (const Loaded& b : shards) checkIntegration(b);
    std::vector<const Loaded*> byIndex(std::size_t(a.count), nullptr);
    for (const Loaded& b : shards) {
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
    const int m = a.total;
    for (int i = 0; i < a.count; ++i) {
      const Loaded& b = *byIndex[std::size_t(i)];
      const RealizationRange r = partRange(m, i, a.count);
      if (b.first != r.first || b.realizations != r.count)
        refuse(b.file, "holds realizations [" + std::to_string(b.first) + ", " +
                           std::to_string(b.first + b.realizations) + "), shard " + std::to_string(i) + "/" +
                           std::to_string(a.count) + " of " + std::to_string(m) + " realizations is [" +
                           std::to_string(r.first) + ", " + std::to_string(r.first + r.count) + ")");
      for (std::size_t k = 0; k < b.renders.size(); ++k) {
        const RealizationRange want = partRange(b.spps[k], i, a.count), got = b.renders[k];
        if (got.first != want.first || got.count != want.count)
          refuse(b.file, "holds estimates [" + std::to_string(got.first) + ", " +
                             std::to_string(got.first + got.count) + ") of render " + std::to_string(k) + ", shard " +
                             std::to_string(i) + "/" + std::to_string(a.count) + " of " + std::to_string(b.spps[k]) +
                             " is [" + std::to_string(want.first) + ", " + std::to_string(want.first + want.count) +
                             ")");
      }
      if (b.state.payload == kWelfordSheet &&
          b.state.manifest["timings"]["effect_costs"].size() != a.state.manifest["timings"]["effect_costs"].size())
        refuse(b.file, "measured other effects than " + a.file);
      const RealizationRange p = partRange(b.perInstance, i, a.count);  // the prediction's: part i of M
      if (b.predicts && (b.predictedFirst != p.first || b.predicted != p.count))
        refuse(b.file, "holds the prediction's realizations [" + std::to_string(b.predictedFirst) + ", " +
                           std::to_string(b.predictedFirst + b.predicted) + "), shard " + std::to_string(i) + "/" +
                           std::to_string(a.count) + " of M = " + std::to_string(b.perInstance) + " is [" +
                           std::to_string(p.first) + ", " + std::to_string(p.first + p.count) + ")");
    }
  }
  std::vector<MergedRun> merged;
  for (auto& [stem, shards] : runs) {
    std::vector<const Loaded*> byIndex(shards.size());
    for (const Loaded& b : shards) byIndex[std::size_t(b.index)] = &b;
    MergedRun run;
    const Loaded& a = *byIndex.front();
    run.manifest = a.state.manifest;
    run.payload = a.state.payload;
    const bool estimates = run.payload == kEstimates;
    if (estimates) {
      run.estimates.assign(a.segments * std::size_t(a.total), 0.0);
      run.prediction.assign(a.predictedBlocks * std::size_t(a.perInstance) * a.predictionWidth(), 0.0);
    } else if (run.payload == kWelfordImage) {
      run.image.width = a.width, run.image.height = a.height;
      run.image.values.assign(PixelStats::valuesFor(a.width, a.height), 0.0);
    } else if (run.payload == kWelfordSheet) {
      run.images.assign(a.renders.size() + 1,
                        {a.width, a.height, 0, std::vector<double>(PixelStats::valuesFor(a.width, a.height), 0.0)});
    } else {
      run.state.k = a.state.state.k;
      run.state.values.assign(4 * Accumulator::elements(run.state.k), 0.0);
    }
    for (const Loaded* b : byIndex) {
      // One shard's state in memory at a time; a corrupt one still stops the merge before any output.
      const StateFile full = readStateFile(b->path);
      if (full.manifest != b->state.manifest) refuse(b->file, "changed while it was being merged");
      if (run.payload == kWelfordImage) {
        mergeInto(run.image, {a.width, a.height, b->realizations, full.pixels});
      } else if (run.payload == kWelfordSheet) {
        const auto size = std::ptrdiff_t(PixelStats::valuesFor(a.width, a.height));
        for (std::size_t k = 0; k < run.images.size(); ++k) {
          const auto from = full.pixels.begin() + std::ptrdiff_t(k) * size;
          mergeInto(run.images[k], {a.width, a.height, k == 0 ? b->realizations : b->renders[k - 1].count,
                                    std::vector<double>(from, from + size)});
        }
      } else if (!estimates) {
        mergeInto(run.state, full.state);
      } else {
        // Series s of the shard is realizations [first, first + count) of series s of the run.
        const auto count = std::ptrdiff_t(b->realizations);
        for (std::size_t series = 0; series < a.segments; ++series)
          std::copy(full.estimates.begin() + std::ptrdiff_t(series) * count,
                    full.estimates.begin() + std::ptrdiff_t(series + 1) * count,
                    run.estimates.begin() + std::ptrdiff_t(series * std::size_t(a.total)) + b->first);
        // Then per prediction block its measured estimates and spectra: realizations [first, first + count) of M.
        auto from = full.estimates.begin() + std::ptrdiff_t(a.segments) * count;
        const auto m = std::ptrdiff_t(a.perInstance), predicted = std::ptrdiff_t(b->predicted),
                   spectra = std::ptrdiff_t(a.predictionWidth()) - 1;
        for (std::size_t block = 0; block < a.predictedBlocks; ++block) {
          const auto to = run.prediction.begin() + std::ptrdiff_t(block) * m * (1 + spectra);
          std::copy(from, from + predicted, to + b->predictedFirst);
          from += predicted;
          std::copy(from, from + predicted * spectra, to + m + b->predictedFirst * spectra);
          from += predicted * spectra;
        }
      }
      const nlohmann::json& m = b->state.manifest;
      // An integration shard has no check of its own to report: point location that fails stops the shard.
      const bool passed = estimates || (m.contains("check") && m["check"].value("passed", false));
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
