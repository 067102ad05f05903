// Command-line values through the same bounds as experiment files (common/limits.h): checked on the text before
// CLI11 converts it, so an out-of-range integer is named with its limit instead of saturating or wrapping.
// Failures are CLI11 validation errors: one line "stochspec: --OPTION: message", exit code 2.
#pragma once

#include <CLI/CLI.hpp>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "common/limits.h"
#include "spectrum/gpu_spectrum.h"

namespace stochspec {

// Parses the command line; the exit code when parsing ends the program (0 after --help or --version, Exit::usage
// with one "stochspec: message" line for a bad command line), nothing when the program goes on.
std::optional<int> parseCommandLine(CLI::App& app, int argc, char** argv);

// An integer in `bound`.
CLI::Validator inBound(const IntBound& bound);

// A non-empty path: "" would otherwise mean the current folder or fail with the system's "Invalid argument".
CLI::Validator nonEmptyPath(const std::string& what);

// Where a verb writes when --out is not given: stochspec-out/ in the current folder (git-ignored), or
// $STOCHSPEC_OUT. Never the repository's tracked results/, which only scripts/regenerate-results.sh writes.
std::string outputRoot();

// --out DIR, which must not be empty.
CLI::Option* addOutOption(CLI::App* cmd, const std::shared_ptr<std::string>& out, const std::string& help);

// --plot-script FILE: the user's own plot script, run only because the command line names it (experiment files
// choose the suite's scripts by name).
CLI::Option* addPlotScriptOption(CLI::App* cmd, const std::shared_ptr<std::string>& script);

// --method direct|nufft|auto and --tolerance ε (docs/nufft.md), for every verb that computes spectra.
struct MethodOptions {
  std::string method = "auto";
  double tolerance = std::numeric_limits<double>::quiet_NaN();  // not given: the precision's finest (below)
  std::string upsampling = "auto";                              // --upsampling 2|1.25|auto: the NUFFT's σ
  std::string costModel;  // --cost-model FILE: auto's constants from a bench.json; empty: the built-in ones
};
// Returns the options (--method, --tolerance, --upsampling, --cost-model), so that a verb can refuse them for inputs
// that compute no spectrum.
std::vector<CLI::Option*> addMethodOptions(CLI::App* cmd, const std::shared_ptr<MethodOptions>& options);
// Copies them into `spectrum` (set spectrum.precision first): a tolerance not given is the finest the precision's
// NUFFT reaches, 1e-6 in fp32 and 1e-12 in fp64, so that auto (the default) keeps each mode's accuracy class.
// Throws Error(Exit::usage) for an unknown method or σ, a tolerance the precision (or the σ asked for) does not
// reach, or nufft with naive32 (auto then takes the direct sum); reads the cost model (Error(Exit::input) for a
// file it cannot use).
void applyMethodOptions(const MethodOptions& options, SpectrumOptions& spectrum);

}  // namespace stochspec
