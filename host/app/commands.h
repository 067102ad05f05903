// The CLI verbs. Each registers its options on a CLI11 subcommand and returns a callable that runs it.
#pragma once

#include <CLI/CLI.hpp>
#include <filesystem>
#include <functional>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "app/options.h"
#include "io/experiment.h"
#include "io/points_file.h"
#include "io/spectrum_files.h"
#include "measures/measures.h"
#include "render/render_files.h"
#include "samplers/sampler_key.h"
#include "shard/merge.h"
#include "shard/shard.h"
#include "spectrum/check.h"
#include "spectrum/gpu_spectrum.h"
#include "vk/context.h"

namespace stochspec {

struct GlobalOptions {
  std::string device;  // "" automatic, an index or name substring, "all", or a comma-separated list of those
  bool validate = false;
};

using Command = std::function<int()>;

Command addDevicesCommand(CLI::App& app, const GlobalOptions& global);
Command addSpectrumCommand(CLI::App& app, const GlobalOptions& global);
Command addRunCommand(CLI::App& app, const GlobalOptions& global);
Command addBenchCommand(CLI::App& app, const GlobalOptions& global);
Command addAnalyzeCommand(CLI::App& app, const GlobalOptions& global);
Command addPointsCommand(CLI::App& app, const GlobalOptions& global);
Command addTheoryCommand(CLI::App& app, const GlobalOptions& global);
Command addIntegrateCommand(CLI::App& app, const GlobalOptions& global);
Command addRenderCommand(CLI::App& app, const GlobalOptions& global);
Command addMergeCommand(CLI::App& app, const GlobalOptions& global);
Command addMeasureCommand(CLI::App& app, const GlobalOptions& global);

// --measures LIST and --bins B (measure, analyze); measureOptions validates them for N points before any device
// work, runMeasures computes them with a progress bar (host/measures/measures.h).
void addMeasureOptions(CLI::App* cmd, const std::shared_ptr<std::string>& measures,
                       const std::shared_ptr<long long>& bins, const std::string& measuresHelp);
MeasureOptions measureOptions(const std::string& measures, long long bins, int n);
MeasuresResult runMeasures(vk::Context& ctx, const PointSet& points, MeasureOptions options, const std::string& stem);

// The options every file-driven verb shares. `stochspec run FILE` passes its own to the verb that owns the file's
// kind (io/file_kind.h), so `run` and the specialised verb do the same thing.
struct FileOptions {
  std::string file, out, plotScript;
  bool noPlot = false;
};
// `method`: theory's --method and --tolerance (fig4's measured spectra; `given`: on the command line, which the
// closed-form kinds refuse).
int runTheoryFile(const GlobalOptions& global, const FileOptions& options, const MethodOptions& method = {},
                  bool methodGiven = false);
Command addViewCommand(CLI::App& app, const GlobalOptions& global);

// Creates the device context, runs `body`, and destroys the context. Messages from the validation layer turn
// into Error(Exit::internal): a run that the layer complains about is not a clean run.
int withContext(const GlobalOptions& global, const std::function<int(vk::Context&)>& body);
// The same with one context per device that --device names: "all" (every usable device the loader sees) or a
// comma-separated list (an entry twice opens that device twice: two logical devices, two queues).
int withContexts(const GlobalOptions& global, const std::function<int(const std::vector<vk::Context*>&)>& body);

// One spectrum job: compute on the device(s), check against the CPU twin, write <stem>.exr, <stem>.radial.csv and
// <stem>.json into `outDir` (and the points to `dumpPoints` when not empty). Returns the manifest.
// Realizations are accumulated in `split` parts (one per device when several are given), each from a fresh state,
// merged in part order with Chan's update: bitwise what merging `split` shards gives (docs/shards.md). With a
// shard, only its realizations are computed and `<stem>.shard-i-of-n.state` is written instead of the outputs.
// A single-part job checkpoints its state to `<stem>[.shard-i-of-n].checkpoint.state` every checkpointSeconds
// (0: never) and, with `resume`, continues from that file when it exists.
struct SpectrumJob {
  SamplerRun run;
  SpectrumOptions options;
  std::filesystem::path outDir, dumpPoints;
  std::string stem, label;
  bool gallery = false;
  RingBinning rings = RingBinning::centred;
  ShardSpec shard;
  int split = 1;
  bool resume = false;
  double checkpointSeconds = 5;
  bool keepState = false;  // also <stem>.state: the whole run's accumulator state (fp64)
  // The user's points (analyze) instead of the sampler's: every realization read, of which the job computes its
  // range; `input` describes them (the manifest's "input", inputJson).
  const PointSet* points = nullptr;
  nlohmann::json input;
  // A spectrum list's shards: what merge needs for experiment.json and the plot (experimentJson).
  nlohmann::json experiment;
};
nlohmann::json runSpectrumJob(const std::vector<vk::Context*>& devices, const SpectrumJob& job);

// --shard, --split, --resume and --checkpoint-seconds, shared by spectrum and run; apply() validates them
// against M and the devices and copies them into a job.
struct ShardOptions {
  std::string shard;
  long long split = 1;
  bool resume = false;
  double checkpointSeconds = 5;
  bool keepState = false;
};
// Returns the options it added, so that a verb can refuse them where they do not apply.
std::vector<CLI::Option*> addShardOptions(CLI::App* cmd, const std::shared_ptr<ShardOptions>& options);
void applyShardOptions(const ShardOptions& options, const GlobalOptions& global, SpectrumJob& job);

// A render sheet, whole (in --split parts) or one shard of every render of it (--shard), checkpointed (--resume,
// --checkpoint-seconds; --keep-state does not apply).
int runSheetFile(const GlobalOptions& global, const FileOptions& options, const ShardOptions& shard);
// A scene rendered with the render verb's defaults (jitter, 16 spp, a 1024 spp reference), or one shard of it
// (--shard, --split, --resume and --checkpoint-seconds of `shard`; --keep-state does not apply).
int runSceneFile(const GlobalOptions& global, const FileOptions& options, const ShardOptions& shard);
// An integration experiment, whole or (--shard, --split of `shard`; its other fields do not apply) one shard of it.
int runIntegrationFile(const GlobalOptions& global, const FileOptions& options, const ShardOptions& shard);
// `merge` of integrate shards (estimates): writes what the unsharded run writes into `outDir`; returns its plot (the
// suite script the shards name, or `plotScript`; none with `noPlot`), to run after every data file, or {}.
std::function<void()> writeMergedIntegration(const MergedRun& merged, const std::filesystem::path& outDir, bool noPlot,
                                             const std::string& plotScript);

// A spectrum list (experiments/fig2.toml), whole or one shard of it.
int runSpectrumListFile(const GlobalOptions& global, const FileOptions& options, const ShardOptions& shard,
                        const MethodOptions& method);

// What a spectrum list's shards carry for merge: the experiment's name, description, its runs' stems in order and
// its plot (`script`: the suite script's name, null for none or the user's own; `title`).
nlohmann::json experimentJson(const Experiment& ex);
// experiment.json's entry for one run, from the run's manifest.
nlohmann::json experimentRunJson(const std::string& label, const std::string& key, const std::string& stem,
                                 const nlohmann::json& manifest);
// experiment.json (`device`: null when merged from shards), and the experiment's plot, <name>.png.
void writeExperimentJson(const std::filesystem::path& outDir, const vk::DeviceInfo* device, const std::string& name,
                         const std::string& description, const nlohmann::json& runs);
void plotExperiment(const std::filesystem::path& script, const std::string& title, const std::string& name,
                    const std::filesystem::path& outDir);

// analyze's "input" object (files and formats, n, realizations, wrap, the points' CRC-32) and the CSV's origin line
// for it on K; merge re-reads the points from it for its check.
nlohmann::json inputJson(const std::vector<std::filesystem::path>& paths, const std::vector<PointFormat>& formats,
                         PointFormat requested, bool wrap, const PointSet& points);
std::string inputComment(const nlohmann::json& input, int k);
PointSet readInputPoints(const nlohmann::json& input);

// What every verb that computes a spectrum writes: <stem>.exr, <stem>.radial.csv (with `extraColumns`, e.g. theory
// curves) and <stem>.json into `outDir`, and all the points to `dumpPoints` when not empty (the result must then
// hold them). The manifest names where the points came from under `originKey` ("sampler" for generated points,
// "input" for the user's files); `originComment` says the same in the CSV. Returns the manifest.
struct SpectrumOutputs {
  std::filesystem::path outDir, dumpPoints;
  std::string stem, label;
  std::string originKey;
  nlohmann::json origin;
  std::string originComment;
  std::vector<CsvColumn> extraColumns;
  RingBinning rings = RingBinning::centred;
  bool gallery = false;  // also <stem>.points.txt (realization 0) and <stem>.spectra.npy for plot_gallery.py
  nlohmann::json extra = nlohmann::json::object();  // more manifest fields ("devices", "shards", "layout")
};
// `devices`: what computed it, each with its realizations (several: the manifest lists them; none: a merge, whose
// `extra` names the shards and their devices). `timestamps`: whether the timings came from GPU timestamps.
nlohmann::json writeSpectrumOutputs(const std::vector<vk::DeviceInfo>& devices, bool timestamps,
                                    const SpectrumOutputs& out, const SpectrumOptions& options,
                                    const SpectrumResult& result, const CheckResult& check);

// The manifest's "method" object: the method asked for, what ran and why, and the NUFFT's tolerance, kernel width,
// fine grid and fixed-point bits when it ran.
nlohmann::json methodJson(const SpectrumOptions& options, const SpectrumResult& result);

// The manifest's "sampler" object and the CSV's origin line for a sampler run of M realizations on K.
nlohmann::json samplerJson(const SamplerRun& run);
std::string samplerComment(const SamplerRun& run, int realizations, int k);
// What runSpectrumJob passes to writeSpectrumOutputs for `job` computed with `options` (also the viewer's save).
SpectrumOutputs samplerOutputs(const SpectrumJob& job, const SpectrumOptions& options);

}  // namespace stochspec
