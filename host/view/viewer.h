// `stochspec view`: live accumulation of one sampler's spectra in a window, or saved EXRs (docs/view.md).
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "samplers/sampler_key.h"
#include "spectrum/gpu_spectrum.h"
#include "vk/context.h"

namespace stochspec::view {

struct ViewOptions {
  SamplerRun run;
  SpectrumOptions spectrum;
  int target = 0;          // stop accumulating at M realizations (0: never)
  std::uint32_t show = 0;  // gpu::kShow*
  std::filesystem::path outDir, script;
  std::vector<std::filesystem::path> files;  // saved spectra to show instead of a live run
  int width = 1024, height = 768;
};

// The help text of the keys (also in --help).
extern const char* const kKeyHelp;

// Opens the window and runs until it is closed. Throws Error(Exit::noDevice) when there is no display.
int runViewer(const vk::ContextOptions& context, const ViewOptions& options);

}  // namespace stochspec::view
