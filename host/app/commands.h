// The CLI verbs. Each registers its options on a CLI11 subcommand and returns a callable that runs it.
#pragma once

#include <CLI/CLI.hpp>
#include <filesystem>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "io/spectrum_files.h"
#include "samplers/sampler_key.h"
#include "spectrum/check.h"
#include "spectrum/gpu_spectrum.h"
#include "vk/context.h"

namespace stochspec {

struct GlobalOptions {
  std::string device;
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

// The options every file-driven verb shares. `stochspec run FILE` passes its own to the verb that owns the file's
// kind (io/file_kind.h), so `run` and the specialised verb do the same thing.
struct FileOptions {
  std::string file, out, plotScript;
  bool noPlot = false;
};
int runSpectrumListFile(const GlobalOptions& global, const FileOptions& options);
int runTheoryFile(const GlobalOptions& global, const FileOptions& options);
int runIntegrationFile(const GlobalOptions& global, const FileOptions& options);
int runSheetFile(const GlobalOptions& global, const FileOptions& options);
// A scene rendered with the render verb's defaults (random sampling, 16 spp, a 1024 spp reference).
int runSceneFile(const GlobalOptions& global, const FileOptions& options);

// Creates the device context, runs `body`, and destroys the context. Messages from the validation layer turn
// into Error(Exit::internal): a run that the layer complains about is not a clean run.
int withContext(const GlobalOptions& global, const std::function<int(vk::Context&)>& body);

// One spectrum job: compute on the device, check against the CPU twin, write <stem>.exr, <stem>.radial.csv and
// <stem>.json into `outDir` (and the points to `dumpPoints` when not empty). Returns the manifest.
struct SpectrumJob {
  SamplerRun run;
  SpectrumOptions options;
  std::filesystem::path outDir, dumpPoints;
  std::string stem, label;
  bool gallery = false;
  RingBinning rings = RingBinning::centred;
};
nlohmann::json runSpectrumJob(vk::Context& ctx, const SpectrumJob& job);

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
};
nlohmann::json writeSpectrumOutputs(vk::Context& ctx, const SpectrumOutputs& out, const SpectrumOptions& options,
                                    const SpectrumResult& result, const CheckResult& check);

}  // namespace stochspec
