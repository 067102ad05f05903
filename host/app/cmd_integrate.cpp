// `stochspec integrate`: secondary estimators of the integrands of host/integrate on the device, either from
// the command line (-s KEYS --integrand I -n N… [--predict]) or from an experiment file (the paper's Figures 5,
// 6 and 10: experiments/fig5.toml, fig6.toml, fig10.toml).
#include <toml++/toml.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <complex>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <map>
#include <sstream>

#include "app/commands.h"
#include "app/options.h"
#include "app/plot_script.h"
#include "app/progress.h"
#include "common/error.h"
#include "common/limits.h"
#include "integrate/convergence.h"
#include "integrate/gpu_integrate.h"
#include "integrate/hypotheses.h"
#include "integrate/integrands.h"
#include "integrate/integrate_experiment.h"
#include "integrate/integrate_report.h"
#include "integrate/predict.h"
#include "io/atomic_file.h"
#include "io/experiment.h"
#include "io/file_kind.h"
#include "io/manifest.h"
#include "io/toml_fields.h"
#include "samplers/gpu_samplers.h"
#include "shard/integrate_checkpoint.h"
#include "shard/merge.h"
#include "shard/shard.h"
#include "shard/state_file.h"

namespace stochspec {
namespace {

using Config = IntegrateExperiment;

nlohmann::json manifestJson(const vk::DeviceInfo* device, const Config& c, double wallMs, double gpuMs,
                            nlohmann::json fields) {
  fields["experiment"] = c.name;
  fields["description"] = c.description;
  fields["config"] = integrateConfigJson(c);
  fields["timings"] = {{"wall_ms", wallMs}, {"device_submissions_ms", gpuMs}};
  return provenanceJson(device, fields);
}

void runPlot(const Config& c, const std::filesystem::path& outDir) {
  if (c.plotScript.empty()) return;
  const std::string png = (outDir / (c.name + ".png")).string();
  runPlotScript(c.plotScript, {c.kind == "fig10" ? "fig10" : "fig5", png, (outDir / (c.name + ".csv")).string(),
                               "--title", c.plotTitle});
  std::fprintf(stderr, "stochspec: wrote %s\n", png.c_str());
}

// The prediction's integrand: trig instance 0 of the experiment's seed.
Integrand predictionIntegrand(const Config& c) { return makeIntegrand(IntegrandFamily::trig, c.seed, 0, c.params); }

// What eq 3–5 need of realizations [first, first + count) of [0, M), for each (key, N) of strategies × N in order:
// the device's estimates of the prediction's integrand (seed) and the spectra at its frequencies of independent
// realizations (seed + 1). Both are per realization, so the prediction splits and merges as estimates do.
struct PredictionInputs {
  std::vector<std::vector<double>> measured;               // per (key, N)
  std::vector<std::vector<std::complex<double>>> spectra;  // per (key, N), spectraAtTerms's layout
};

// The inputs of `range`, computed in `parts` parts concatenated (a part may be empty: shards beyond M).
PredictionInputs predictionInputs(vk::Context& ctx, Integrator& integrator, const Config& c, RealizationRange range,
                                  int parts) {
  const Integrand f = predictionIntegrand(c);
  const auto terms = trigSpectrum(f);
  PredictionInputs in;
  for (const std::string& key : c.strategies)
    for (int n : c.ns) {
      std::vector<double>& measured = in.measured.emplace_back();
      std::vector<std::complex<double>>& spectra = in.spectra.emplace_back();
      for (int p = 0; p < parts; ++p) {
        const RealizationRange part = partRange(range.count, p, parts);
        if (part.count == 0) continue;
        const int first = range.first + part.first;
        const auto est = integrator.estimate(validatedRun(key, n, c.seed), c.m, {{f}}, first, part.count);
        measured.insert(measured.end(), est[0].begin(), est[0].end());
        const auto s = spectraAtTerms(terms, samplePoints(ctx, validatedRun(key, n, c.seed + 1), part.count, first));
        spectra.insert(spectra.end(), s.begin(), s.end());
      }
    }
  return in;
}

// In a state file's payload, after the estimates: per (key, N), the measured estimates, then the spectra as
// (re, im) pairs (docs/shards.md, version 2).
void appendPrediction(std::vector<double>& out, const PredictionInputs& in) {
  for (std::size_t b = 0; b < in.measured.size(); ++b) {
    out.insert(out.end(), in.measured[b].begin(), in.measured[b].end());
    for (const std::complex<double>& s : in.spectra[b]) out.push_back(s.real()), out.push_back(s.imag());
  }
}

// The whole run's inputs from merged shards (MergedRun::prediction: that layout over realizations [0, M)).
PredictionInputs mergedPrediction(const Config& c, const std::vector<double>& values) {
  const std::size_t m = std::size_t(c.m), terms = trigSpectrum(predictionIntegrand(c)).size();
  PredictionInputs in;
  for (auto at = values.begin(); at != values.end();) {
    in.measured.emplace_back(at, at + std::ptrdiff_t(m));
    at += std::ptrdiff_t(m);
    std::vector<std::complex<double>>& spectra = in.spectra.emplace_back();
    for (std::size_t v = 0; v < m * terms; ++v, at += 2) spectra.emplace_back(at[0], at[1]);
  }
  return in;
}

// Eq 3–5 for the prediction's integrand from the inputs of every realization [0, M): prediction.csv and .md.
void writePrediction(const Config& c, const PredictionInputs& in, const std::string& device,
                     const std::filesystem::path& outDir) {
  const Integrand f = predictionIntegrand(c);
  const auto terms = trigSpectrum(f);
  std::ostringstream csv, md;
  csv << integrationCsvHeader(device, c)
      << "# error = F - I = sum over w of fhat(-w) S(w) (eq 3); the paper's Delta = I - F\n"
      << "strategy,n,bias,bias_se,bias_eq4,bias_eq4_se,variance,variance_eq5,variance_exact\n";
  md << "# Bias and variance predicted from sampling spectra (eq 4, 5)\n\n"
     << "Integrand: trig instance 0 (seed " << c.seed << "), " << f.terms.size() << " cosine/sine pairs with "
     << "|ω|∞ ≤ " << c.params.trigBand << ", the first three on the aliases (B,0), (0,B), (B,B). Measured: " << c.m
     << " device estimates; predicted: spectra of " << c.m << " independent realizations (seed " << c.seed + 1
     << "). Exact variance = Σ_ω Σ_ω' f̂(−ω) f̂(−ω')* Cov(S(ω), S(ω')), i.e. eq 5 plus every cross-covariance.\n\n"
     << "| strategy | N | bias (measured) | bias eq 4 | variance (measured) | eq 5 | exact | eq 5 / exact |\n"
     << "|---|---|---|---|---|---|---|---|\n";
  std::size_t b = 0;
  for (const std::string& key : c.strategies)
    for (int n : c.ns) {
      const std::vector<double>& est = in.measured[b];
      const EstimateSummary s = summarizeEstimates(est, c.m, {f.reference});
      double variance = 0;
      for (double e : est) variance += std::pow(e - f.reference - s.meanError, 2) / (c.m - 1);
      const SpectralPrediction p = predictFromSpectra(terms, in.spectra[b++], c.m);
      csv << csvKey(key) << "," << n << "," << formatG(s.meanError) << "," << formatG(s.meanErrorSe) << ","
          << formatG(p.bias) << "," << formatG(p.biasSe) << "," << formatG(variance) << "," << formatG(p.varianceEq5)
          << "," << formatG(p.varianceExact) << "\n";
      md << "| " << key << " | " << n << " | " << formatG(s.meanError, 3) << " ± " << formatG(s.meanErrorSe, 2) << " | "
         << formatG(p.bias, 3) << " ± " << formatG(p.biasSe, 2) << " | " << formatG(variance, 3) << " | "
         << formatG(p.varianceEq5, 3) << " | " << formatG(p.varianceExact, 3) << " | "
         << (p.varianceExact > 1e-20 ? formatG(p.varianceEq5 / p.varianceExact, 3) : std::string("–")) << " |\n";
    }
  writeTextFile(outDir / "prediction.csv", csv.str());
  writeTextFile(outDir / "prediction.md", md.str());
}

// How an integration run splits its realizations [0, instances·m) of every (key, N): shard i of n computes part
// i only and writes its estimates; --split n computes its range in n parts, concatenated in order. A run in one
// part checkpoints its estimates every checkpointSeconds (0: never) and, with `resume`, continues from them.
struct Sharding {
  ShardSpec shard;
  int split = 1;
  bool resume = false;
  double checkpointSeconds = 5;
};

Sharding parseSharding(const ShardOptions& options) {
  Sharding s;
  if (!options.shard.empty()) s.shard = parseShard(options.shard, "--shard");
  s.split = int(options.split);
  if (options.resume && s.split != 1)
    throw Error(Exit::usage, "--resume: only a run in one part checkpoints (use --shard to split)");
  s.resume = options.resume;
  s.checkpointSeconds = options.checkpointSeconds;
  return s;
}

// Called after each submission with a reader of the estimates of the (key, N) in progress so far.
using CheckpointHook = std::function<void(const std::function<EstimateSet()>& soFar)>;

// The estimates of `range`, in `parts` parts concatenated: a realization's estimate never depends on its part.
// `out` holds a checkpoint's prefix of the range (one part only) or is empty.
EstimateSet estimateParts(Integrator& integrator, const SamplerRun& run, const Config& c,
                          const std::vector<std::vector<Integrand>>& integrands, RealizationRange range, int parts,
                          EstimateSet out, const CheckpointHook& checkpoint) {
  out.resize(integrands.size());
  const auto have = int(out[0].size());
  for (int p = 0; p < parts; ++p) {
    RealizationRange part = partRange(range.count, p, parts);
    part.first += have, part.count -= have;  // have = 0 unless one part
    auto prefixed = [&](int, const std::function<EstimateSet()>& soFar) {
      checkpoint([&] {
        EstimateSet all = out;
        const EstimateSet more = soFar();
        for (std::size_t k = 0; k < all.size(); ++k) all[k].insert(all[k].end(), more[k].begin(), more[k].end());
        return all;
      });
    };
    const EstimateSet est = integrator.estimate(run, c.m, integrands, range.first + part.first, part.count, {},
                                                checkpoint ? prefixed : Integrator::CheckpointFn{});
    for (std::size_t k = 0; k < out.size(); ++k) out[k].insert(out[k].end(), est[k].begin(), est[k].end());
  }
  return out;
}

// A run's checkpoint (shard/integrate_checkpoint.h): loaded with --resume, saved every checkpointSeconds.
class IntegrationCheckpoint {
 public:
  IntegrationCheckpoint(const Config& c, const Sharding& sharding, RealizationRange range,
                        const std::filesystem::path& outDir)
      : manifest_({{"kind", "checkpoint"},
                   {"tool", toolJson()},
                   {"stem", c.name},
                   {"config", integrateConfigJson(c)},
                   {"shard",
                    {{"index", sharding.shard.index},
                     {"count", sharding.shard.count},
                     {"first", range.first},
                     {"realizations", range.count}}}}),
        path_(outDir / checkpointName(c.name, sharding.shard)) {
    if (!sharding.resume) return;
    if (!std::filesystem::exists(path_)) {
      std::fprintf(stderr, "stochspec: %s: no checkpoint, starting from the first realization\n",
                   path_.string().c_str());
      return;
    }
    resumed_ = readIntegrationCheckpoint(path_, manifest_);
    std::size_t done = 0;
    for (const auto& [key, set] : resumed_) done += set.empty() ? 0 : set[0].size();
    std::fprintf(stderr, "stochspec: %s: resuming after %zu realizations of %zu (sampler, N)\n", path_.string().c_str(),
                 done, resumed_.size());
  }

  // The checkpoint's estimates of (key, N): a prefix of the range, or none.
  EstimateSet resumed(const EstimateKey& key) const {
    const auto at = resumed_.find(key);
    return at == resumed_.end() ? EstimateSet{} : at->second;
  }
  // The finished (key, N) of `order` (their estimates in `done`), then `current` with its `partial` estimates.
  void save(const std::vector<EstimateKey>& order, const std::map<EstimateKey, EstimateSet>& done,
            const EstimateKey& current, const EstimateSet& partial) const {
    CheckpointBlocks blocks;
    for (const EstimateKey& key : order) blocks.emplace_back(key, &done.at(key));
    blocks.emplace_back(current, &partial);
    writeIntegrationCheckpoint(path_, manifest_, blocks);
  }
  void remove() const {
    std::error_code ec;
    std::filesystem::remove(path_, ec);  // the run is whole: nothing to resume
  }

 private:
  nlohmann::json manifest_;
  std::filesystem::path path_;
  std::map<EstimateKey, EstimateSet> resumed_;
};

// One shard's state: every (key, N) of estimateKeys(c), its estimates of `range` (docs/shards.md, version 2), and
// with --predict the prediction's inputs of `predicted` (part i of M).
void writeShardState(vk::Context& ctx, const Config& c, const Sharding& sharding, RealizationRange range,
                     const std::map<EstimateKey, EstimateSet>& estimates, RealizationRange predicted,
                     const PredictionInputs& prediction, double wallMs, double gpuMs,
                     const std::filesystem::path& outDir) {
  StateFile file;
  file.payload = kEstimates;
  nlohmann::json blocks = nlohmann::json::array();
  for (const EstimateKey& key : estimateKeys(c)) {
    blocks.push_back({{"sampler", key.first}, {"n", key.second}});
    for (const std::vector<double>& e : estimates.at(key))
      file.estimates.insert(file.estimates.end(), e.begin(), e.end());
  }
  file.manifest = {
      {"kind", "shard"},
      {"tool", toolJson()},
      {"stem", c.name},
      {"config", integrateConfigJson(c)},
      {"estimates", blocks},
      {"shard",
       {{"index", sharding.shard.index},
        {"count", sharding.shard.count},
        {"first", range.first},
        {"realizations", range.count}}},
      {"devices", {{{"device", deviceJson(ctx.info)}, {"first", range.first}, {"realizations", range.count}}}},
      {"timings", {{"wall_ms", wallMs}, {"device_submissions_ms", gpuMs}}},
      {"host", hostJson()},
      {"command", commandLine()}};
  if (c.predict) {
    nlohmann::json predictedBlocks = nlohmann::json::array();
    for (const std::string& key : c.strategies)
      for (int n : c.ns) predictedBlocks.push_back({{"sampler", key}, {"n", n}});
    file.manifest["prediction"] = {{"blocks", predictedBlocks},
                                   {"terms", trigSpectrum(predictionIntegrand(c)).size()},
                                   {"first", predicted.first},
                                   {"realizations", predicted.count}};
    appendPrediction(file.estimates, prediction);
  }
  const std::filesystem::path path = outDir / (shardStem(c.name, sharding.shard) + ".state");
  writeStateFile(path, file);
  std::fprintf(stderr, "stochspec: %s: realizations [%d, %d) of %d for %zu (sampler, N)\n", path.string().c_str(),
               range.first, range.first + range.count, c.instances * c.m, blocks.size());
}

std::vector<std::string> splitKeys(const std::string& s) {
  std::vector<std::string> out;
  std::stringstream in(s);
  for (std::string k; std::getline(in, k, ',');) {
    // A comma also separates parameters (ugjitter:1,0.25): a piece that starts with a digit continues the key.
    if (!out.empty() && !k.empty() && (std::isdigit(static_cast<unsigned char>(k[0])) || k[0] == '.'))
      out.back() += "," + k;
    else
      out.push_back(k);
  }
  return out;
}

// Runs a validated configuration: bias and variance per strategy and N (fig 5, 6), the fig 10 sweep or the
// Figure 6 hypotheses; or, with --shard, only the shard's estimates, written for `stochspec merge`.
int runIntegration(const GlobalOptions& global, const Config& c, const std::filesystem::path& outDir,
                   const Sharding& sharding = {}) {
  const int total = c.instances * c.m;  // ≤ kMaxIntegrationRealizations after validation
  if (sharding.shard.count > total)
    throw Error(Exit::usage, "--shard: " + std::to_string(sharding.shard.count) + " shards of instances × M = " +
                                 std::to_string(total) + " realizations would leave some empty");
  const RealizationRange range =
      sharding.shard.given ? partRange(total, sharding.shard.index, sharding.shard.count) : RealizationRange{0, total};
  if (sharding.split > range.count)
    throw Error(Exit::usage, "--split: " + std::to_string(sharding.split) + " parts of " + std::to_string(range.count) +
                                 " realizations would leave some empty");
  ensureWritableDir(outDir);
  const IntegrationCheckpoint checkpoint(c, sharding, range, outDir);  // read and checked before the device starts
  const int code = withContext(global, [&](vk::Context& ctx) {
    const auto start = std::chrono::steady_clock::now();
    Integrator integrator(ctx);
    const auto integrands = integrandInstances(c);
    const std::vector<EstimateKey> keys = estimateKeys(c);
    Progress progress(c.name);
    std::map<EstimateKey, EstimateSet> estimates;  // each (key, N) computed once, when first asked for
    std::vector<EstimateKey> order;                // the finished ones, in that order
    auto lastCheckpoint = start;
    const EstimateSource source = [&](const std::string& key, int n) -> const EstimateSet& {
      // Not a structured binding: clang 14 (the sanitizer build) refuses to capture one in the lambda below.
      const auto emplaced = estimates.try_emplace({key, n});
      const auto at = emplaced.first;
      if (emplaced.second) {
        progress.update(int(estimates.size()) - 1, int(keys.size()));
        const CheckpointHook save = [&](const std::function<EstimateSet()>& soFar) {
          const auto now = std::chrono::steady_clock::now();
          if (std::chrono::duration<double>(now - lastCheckpoint).count() < sharding.checkpointSeconds) return;
          checkpoint.save(order, estimates, at->first, soFar());
          lastCheckpoint = now;
        };
        at->second = estimateParts(integrator, validatedRun(key, n, c.seed), c, integrands, range, sharding.split,
                                   checkpoint.resumed(at->first),
                                   sharding.split == 1 && sharding.checkpointSeconds > 0 ? save : CheckpointHook{});
        order.push_back(at->first);
      }
      return at->second;
    };
    auto elapsedMs = [&] {
      return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    };
    if (sharding.shard.given) {
      for (const auto& [key, n] : keys) source(key, n);
      // The prediction's realizations [0, M) split by the same rule: part i of M.
      const RealizationRange predicted = partRange(c.m, sharding.shard.index, sharding.shard.count);
      const PredictionInputs prediction =
          c.predict ? predictionInputs(ctx, integrator, c, predicted, sharding.split) : PredictionInputs{};
      writeShardState(ctx, c, sharding, range, estimates, predicted, prediction, elapsedMs(), integrator.gpuMs(),
                      outDir);
      checkpoint.remove();
      return 0;
    }
    nlohmann::json outputs = writeIntegrationReports(c, source, deviceLine(ctx.info), outDir);
    if (c.predict) {
      writePrediction(c, predictionInputs(ctx, integrator, c, {0, c.m}, sharding.split), deviceLine(ctx.info), outDir);
      outputs["prediction_csv"] = "prediction.csv";
      outputs["prediction_md"] = "prediction.md";
    }
    if (!c.plotScript.empty()) outputs["png"] = c.name + ".png";
    const double wallMs = elapsedMs();
    writeJsonFile(outDir / (c.name + ".json"),
                  manifestJson(&ctx.info, c, wallMs, integrator.gpuMs(),
                               {{"outputs", outputs}, {"layout", {{"parts", sharding.split}}}}));
    checkpoint.remove();
    std::fprintf(stderr, "stochspec: %s: %.1f s on %s\n", c.name.c_str(), wallMs / 1000, ctx.info.name.c_str());
    return 0;
  });
  if (code == 0 && !sharding.shard.given) runPlot(c, outDir);
  return code;
}

std::filesystem::path fileOutDir(const FileOptions& options) {
  return options.out.empty() ? std::filesystem::path(outputRoot()) / "integration" : std::filesystem::path(options.out);
}

Config loadFile(const FileOptions& options) {
  Config c = loadIntegrateExperiment(options.file);
  if (!options.plotScript.empty()) c.plotScript = options.plotScript;
  if (options.noPlot) c.plotScript.clear();
  return c;
}

}  // namespace

int runIntegrationFile(const GlobalOptions& global, const FileOptions& options, const ShardOptions& shard) {
  return runIntegration(global, loadFile(options), fileOutDir(options), parseSharding(shard));
}

std::function<void()> writeMergedIntegration(const MergedRun& merged, const std::filesystem::path& outDir, bool noPlot,
                                             const std::string& plotScript) {
  Config c = integrateConfigFromJson(merged.manifest["config"]);  // checked by mergeShards already
  const std::vector<EstimateKey> keys = estimateKeys(c);
  const auto total = std::size_t(c.instances) * std::size_t(c.m);
  std::map<EstimateKey, EstimateSet> estimates;
  auto at = merged.estimates.begin();
  for (const EstimateKey& key : keys) {
    EstimateSet& set = estimates[key];
    for (std::size_t k = 0; k < c.integrands.size(); ++k, at += std::ptrdiff_t(total))
      set.emplace_back(at, at + std::ptrdiff_t(total));
  }
  const EstimateSource source = [&](const std::string& key, int n) -> const EstimateSet& {
    return estimates.at({key, n});
  };
  std::vector<std::string> devices;
  double wallMs = 0, gpuMs = 0;
  for (const nlohmann::json& shard : merged.shards) {
    for (const nlohmann::json& d : shard["devices"]) {
      const nlohmann::json& info = d["device"];
      const std::string line = deviceLine(info);
      if (std::find(devices.begin(), devices.end(), line) == devices.end()) devices.push_back(line);
    }
    wallMs += shard["timings"].value("wall_ms", 0.0);
    gpuMs += shard["timings"].value("device_submissions_ms", 0.0);
  }
  std::string device;
  for (const std::string& d : devices) device += (device.empty() ? "" : "; ") + d;
  // The script first: a name that is not one of the suite's stops the merge before it writes anything.
  const nlohmann::json script = merged.manifest["config"]["plot"]["script"];
  if (!noPlot && (!plotScript.empty() || !script.is_null()))
    c.plotScript = plotScript.empty() ? suitePlotScript(script) : std::filesystem::path(plotScript);
  nlohmann::json outputs = writeIntegrationReports(c, source, device, outDir);
  if (c.predict) {
    writePrediction(c, mergedPrediction(c, merged.prediction), device, outDir);
    outputs["prediction_csv"] = "prediction.csv";
    outputs["prediction_md"] = "prediction.md";
  }
  if (!c.plotScript.empty()) outputs["png"] = c.name + ".png";
  writeJsonFile(
      outDir / (c.name + ".json"),
      manifestJson(nullptr, c, wallMs, gpuMs,
                   {{"outputs", outputs}, {"shards", merged.shards}, {"layout", {{"parts", merged.shards.size()}}}}));
  if (c.plotScript.empty()) return {};
  return [c, outDir] { runPlot(c, outDir); };
}

Command addIntegrateCommand(CLI::App& app, const GlobalOptions& global) {
  CLI::App* cmd =
      app.add_subcommand("integrate", "Integration experiments: bias, variance, convergence (Fig 5, 6, 10)");
  auto options = std::make_shared<FileOptions>();
  auto keys = std::make_shared<std::string>(), integrand = std::make_shared<std::string>("I");
  auto ns = std::make_shared<std::vector<long long>>(std::vector<long long>{256});
  auto m = std::make_shared<long long>(50), instances = std::make_shared<long long>(10);
  auto seed = std::make_shared<long long>(1);
  auto predict = std::make_shared<bool>(false);
  cmd->add_option("experiment", options->file, "Experiment TOML (experiments/fig5.toml, fig6.toml, fig10.toml)")
      ->check(nonEmptyPath("the experiment file"));
  // The settings of an ad-hoc run; an experiment file has its own.
  const std::vector<CLI::Option*> adHoc = {
      cmd->add_option("-s,--sampler", *keys, "Sampler keys, comma-separated (random,jitter,gjitter:0.25)"),
      cmd->add_option("--integrand", *integrand, "I, II, III, zoneplate, trig or gauss")->capture_default_str(),
      cmd->add_option("-n,--points", *ns, "Points per realization (several allowed)")
          ->check(inBound(kPointsBound))
          ->capture_default_str(),
      cmd->add_option("-m,--realizations", *m, "Realizations per instance")
          ->check(inBound(kVarianceRealizationsBound))
          ->capture_default_str(),
      cmd->add_option("--instances", *instances, "Random instances of the integrand")
          ->check(inBound(kInstancesBound))
          ->capture_default_str(),
      cmd->add_option("--seed", *seed, "Seed of integrands and points")
          ->check(inBound(kSeedBound))
          ->capture_default_str(),
      cmd->add_flag("--predict", *predict, "Also predict bias and variance from spectra (eq 4, 5; trig only)")};
  auto shard = std::make_shared<ShardOptions>();
  const std::vector<CLI::Option*> shardFlags = addShardOptions(cmd, shard);
  cmd->add_flag("--no-plot", options->noPlot, "Skip the experiment's plot script");
  addPlotScriptOption(cmd, std::shared_ptr<std::string>(options, &options->plotScript));
  addOutOption(cmd, std::shared_ptr<std::string>(options, &options->out),
               "Output folder (default " + outputRoot() + "/integration, or " + outputRoot() + "/integrate)");
  return [=, &global] {
    for (const CLI::Option* o : shardFlags)
      if (o->get_name() == "--keep-state" && o->count() > 0)
        throw Error(Exit::usage, "--keep-state: an integration's estimates are its whole state (use --shard)");
    if (!options->file.empty()) {
      requireVerb(options->file, parseExperimentFile(options->file), "integrate");
      for (const CLI::Option* o : adHoc)
        if (o->count() > 0)
          throw Error(Exit::usage, o->get_name() + " does not apply to an experiment file (" + options->file +
                                       " sets its own strategies, N, M, instances and seed): edit the file, or "
                                       "leave the file out for an ad-hoc run");
      return runIntegration(global, loadFile(*options), fileOutDir(*options), parseSharding(*shard));
    }
    if (keys->empty()) throw Error(Exit::usage, "integrate needs an experiment file or -s KEYS");
    if (!options->plotScript.empty()) throw Error(Exit::usage, "--plot-script needs an experiment file");
    Config c;
    c.name = "integrate";
    c.strategies = splitKeys(*keys);
    c.integrands = {parseIntegrandFamily(*integrand)};
    for (long long n : *ns) c.ns.push_back(int(n));
    c.m = int(*m);
    c.instances = int(*instances);
    c.seed = std::uint32_t(*seed);
    c.predict = *predict;
    c.slopes = ns->size() >= 3;
    validateIntegrateExperiment(c);
    return runIntegration(
        global, c,
        options->out.empty() ? std::filesystem::path(outputRoot()) / "integrate" : std::filesystem::path(options->out),
        parseSharding(*shard));
  };
}

}  // namespace stochspec
