// The CLI verbs. Each registers its options on a CLI11 subcommand and returns a callable that runs it.
#pragma once

#include <CLI/CLI.hpp>
#include <filesystem>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>

#include "samplers/sampler_key.h"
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
};
nlohmann::json runSpectrumJob(vk::Context& ctx, const SpectrumJob& job);

// The precision modes this build implements (see README, "Precision").
inline const char* const kPrecisionModes[] = {"exact32"};

}  // namespace stochspec
