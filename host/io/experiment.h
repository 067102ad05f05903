// Experiment files (TOML): a named list of spectrum runs that share a grid, and an optional plot script.
//
//   name = "fig2"
//   k = 512                    # frequency grid (even)
//   n = 256                    # points per realization (a run may override)
//   realizations = 20
//   seed = 1
//   gallery = false            # true: also <stem>.points.txt and <stem>.spectra.npy (experiments/plot_gallery.py)
//   measures = ["pcf", "discrepancy", "mindist"]   # spatial measures beside each spectrum (docs/measures.md)
//   pcf_bins = 100             # pair-correlation bins over r ∈ [0, ½)
//   [[spectrum]]
//   sampler = "gjitter:0.1"
//   label = "Gaussian jitter σ = 0.1"
//   measures = []              # a run may override the list (empty: none)
//   [plot]
//   script = "plot_radial"     # one of the suite's experiments/*.py by name; called as script OUT.png RUN_DIR --title
//   T title = "…"
//
// Unknown keys are errors; `name` must be a plain file name (it names the output folder).
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "samplers/sampler_key.h"

namespace stochspec {

struct ExperimentRun {
  SamplerRun sampler;
  int realizations = 0;
  std::string label, stem;  // stem: output file name without extension
  unsigned measures = 0;    // MeasureBits (measures/measures.h); 0: none
  int pcfBins = 100;
};

struct Experiment {
  std::filesystem::path file;
  std::string name, description;
  int k = 512;
  std::vector<ExperimentRun> runs;
  std::filesystem::path plotScript;  // empty: no plot
  std::string plotTitle;
  bool gallery = false;  // `gallery = true`: each run also writes realization 0's points and its spectra images
};

class TomlFields;

// The plot an experiment file asks for: the suite's own script, chosen by name (never a path), so that opening an
// experiment file someone sent never runs their code; a script of the user's runs only with --plot-script FILE.
struct PlotChoice {
  std::filesystem::path script;  // empty: no plot
  std::string title;
};
// The optional [plot] table (keys script, title) of `root`; the title defaults to `fallbackTitle`.
PlotChoice loadPlot(const TomlFields& root, const std::string& fallbackTitle);
// experiments/NAME.py of this build's source tree; Error(Exit::usage) listing the names for any other name.
std::filesystem::path suitePlotScript(const std::string& name);
// The name of `script` when it is one of the suite's (what a state file may carry: merging a file someone sent must
// not run a script it names), else "".
std::string suitePlotScriptName(const std::filesystem::path& script);

// Parses and validates everything (keys, counts, grid size) so that no GPU work starts on a bad file.
// Throws Error(Exit::input, file, line, …) for syntax errors and Error(Exit::usage, file, line, …) for bad values.
Experiment loadExperiment(const std::filesystem::path& file);

// Validation shared with the `spectrum` verb: K even in [2, 8192], M in [1, 10^8]. Throws Error(Exit::usage).
void validateGrid(long long k, long long realizations);

// A file-name-safe stem for a sampler key ("gjitter:0.1" → "gjitter_0.1").
std::string stemForKey(const std::string& key);

}  // namespace stochspec
