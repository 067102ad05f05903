#include "io/experiment.h"

#include <toml++/toml.h>

#include <algorithm>
#include <set>

#include "common/error.h"
#include "common/limits.h"
#include "io/suite_data.h"
#include "io/toml_fields.h"
#include "measures/measures.h"

namespace stochspec {

void validateGrid(long long k, long long realizations) {
  checked(kGridBound, k);
  if (k % 2 != 0) throw Error(Exit::usage, "the frequency grid K must be even (got " + std::to_string(k) + ")");
  checked(kRealizationsBound, realizations);
}

std::string stemForKey(const std::string& key) {
  std::string stem;
  for (char c : key) stem += (std::isalnum(static_cast<unsigned char>(c)) || c == '.' || c == '-') ? c : '_';
  return stem;
}

namespace {

std::vector<std::string> suitePlotScripts() {
  std::vector<std::string> names;
  std::error_code ec;
  for (const auto& e : std::filesystem::directory_iterator(suiteDataDir() / "experiments", ec))
    if (e.path().extension() == ".py") names.push_back(e.path().stem().string());
  std::sort(names.begin(), names.end());
  return names;
}

}  // namespace

std::filesystem::path suitePlotScript(const std::string& name) {
  const std::vector<std::string> names = suitePlotScripts();
  if (names.empty())
    throw Error(Exit::usage, "the suite's plot scripts are missing (" + (suiteDataDir() / "experiments").string() +
                                 "/*.py); run with --no-plot, or name your own with --plot-script FILE");
  if (std::find(names.begin(), names.end(), name) == names.end()) {
    std::string list;
    for (const std::string& n : names) list += (list.empty() ? "" : ", ") + n;
    throw Error(Exit::usage, "'" + name + "' is not one of the suite's plot scripts (" + list +
                                 "); a script of your own runs only when the command line names it: --plot-script "
                                 "FILE");
  }
  return suiteDataDir() / "experiments" / (name + ".py");
}

std::string suitePlotScriptName(const std::filesystem::path& script) {
  const std::string name = script.stem().string();
  return !script.empty() && script == suiteDataDir() / "experiments" / (name + ".py") ? name : "";
}

PlotChoice loadPlot(const TomlFields& root, const std::string& fallbackTitle) {
  PlotChoice plot{{}, fallbackTitle};
  const toml::table* table = root.table("plot");
  if (!table) return plot;
  const TomlFields p(*table, root.file(), "[plot]");
  p.onlyKeys({"script", "title"});
  if (!p.has("script")) p.fail("script", "[plot] needs 'script' (the name of one of the suite's plot scripts)");
  const std::string name = p.text("script", "");
  plot.script = p.at("script", [&] { return suitePlotScript(name); });
  plot.title = p.text("title", fallbackTitle);
  return plot;
}

Experiment loadExperiment(const std::filesystem::path& path) {
  const std::string file = path.string();
  const toml::table root = parseExperimentFile(file);
  const TomlFields f(root, file, "the experiment");
  f.onlyKeys(
      {"name", "description", "k", "n", "realizations", "seed", "gallery", "measures", "pcf_bins", "spectrum", "plot"});
  Experiment ex;
  ex.file = path;
  ex.name = f.fileName("name", path.stem().string());
  ex.description = f.text("description", "");
  ex.gallery = f.boolean("gallery", false);
  const long long k = f.integer("k", 512, kGridBound);
  if (k % 2 != 0) f.fail("k", "'k' (the frequency grid K) must be even (got " + std::to_string(k) + ")");
  const long long n = f.integer("n", 256, kPointsBound);
  const long long m = f.integer("realizations", 20, kRealizationsBound);
  const auto seed = std::uint32_t(f.integer("seed", 1, kSeedBound));
  ex.k = int(k);
  // `measures = [...]`: names as `--measures` takes them; an empty list is none.
  auto measureList = [](const TomlFields& t, unsigned fallback) -> unsigned {
    if (!t.has("measures")) return fallback;
    std::string list;
    for (const std::string& name : t.array<std::string>("measures")) list += (list.empty() ? "" : ",") + name;
    return list.empty() ? 0u : t.at("measures", [&] { return parseMeasures(list); });
  };
  const unsigned measures = measureList(f, 0);
  const int pcfBins = int(f.integer("pcf_bins", 100, {"pcf_bins (pair-correlation bins)", 1, gpu::kMeasureMaxBins}));

  if (f.has("spectrum") && !root.get("spectrum")->is_array_of_tables())
    f.fail("spectrum", "'spectrum' must be a list of tables: write [[spectrum]]");
  const toml::array* runs = root["spectrum"].as_array();
  if (!runs || runs->empty()) f.fail("spectrum", "no [[spectrum]] runs");
  std::set<std::string> stems;
  for (const toml::node& node : *runs) {
    const TomlFields ft(*node.as_table(), file, "[[spectrum]]");
    ft.onlyKeys({"sampler", "label", "n", "realizations", "measures"});
    if (!ft.has("sampler")) throw Error(Exit::usage, file, ft.tableLine(), "[[spectrum]] needs 'sampler'");
    ExperimentRun run;
    const std::string key = ft.text("sampler", "");
    run.sampler.spec = ft.at("sampler", [&] { return parseSamplerKey(key); });
    const long long runN = ft.integer("n", n, kPointsBound);
    ft.at(ft.has("n") ? "n" : "sampler", [&] { validatePointCount(run.sampler.spec, runN); });
    run.sampler.n = int(runN);
    run.realizations = int(ft.integer("realizations", m, kRealizationsBound));
    run.sampler.seed = seed;
    run.measures = measureList(ft, measures);
    run.pcfBins = pcfBins;
    if (run.measures) {
      MeasureOptions options;
      options.measures = run.measures;
      options.bins = pcfBins;
      ft.at(ft.has("measures") ? "measures" : "sampler", [&] {
        validateMeasureOptions(options, run.sampler.n);
        checkPointsInMemory("measures", runN, run.realizations);  // the measures hold every realization's points
      });
    }
    run.label = ft.text("label", run.sampler.spec.key);
    run.stem = stemForKey(run.sampler.spec.key);
    if (!stems.insert(run.stem).second) ft.fail("sampler", "sampler '" + run.sampler.spec.key + "' appears twice");
    ex.runs.push_back(run);
  }
  const PlotChoice plot = loadPlot(f, ex.name);
  ex.plotScript = plot.script;
  ex.plotTitle = plot.title;
  return ex;
}

}  // namespace stochspec
