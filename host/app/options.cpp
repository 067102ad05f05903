#include "app/options.h"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "common/error.h"

namespace stochspec {

std::optional<int> parseCommandLine(CLI::App& app, int argc, char** argv) {
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return app.exit(e);
    std::fprintf(stderr, "stochspec: %s\n", e.what());
    return int(Exit::usage);
  }
  return std::nullopt;
}

CLI::Validator inBound(const IntBound& bound) {
  return CLI::Validator(
      [bound](std::string& text) -> std::string {
        long long value = 0;
        const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
        const bool tooLong = ec == std::errc::result_out_of_range;
        if (end != text.data() + text.size() || (ec != std::errc() && !tooLong))
          return std::string(bound.what) + " must be an integer (got '" + text + "')";
        return !tooLong && value >= bound.lo && value <= bound.hi ? "" : outOfBound(bound, text);
      },
      "[" + showBound(bound.lo) + ", " + showBound(bound.hi) + "]");
}

CLI::Validator nonEmptyPath(const std::string& what) {
  return CLI::Validator(
      [what](std::string& text) -> std::string { return text.empty() ? what + " must not be empty" : ""; }, "");
}

std::string outputRoot() {
  const char* root = std::getenv("STOCHSPEC_OUT");
  return root != nullptr && *root != '\0' ? root : "stochspec-out";
}

CLI::Option* addOutOption(CLI::App* cmd, const std::shared_ptr<std::string>& out, const std::string& help) {
  return cmd->add_option("--out", *out, help)->check(nonEmptyPath("the output folder"));
}

CLI::Option* addPlotScriptOption(CLI::App* cmd, const std::shared_ptr<std::string>& script) {
  return cmd
      ->add_option("--plot-script", *script,
                   "Run your own plot script FILE instead of the experiment's (called with the same arguments)")
      ->check(CLI::ExistingFile);
}

std::vector<CLI::Option*> addMethodOptions(CLI::App* cmd, const std::shared_ptr<MethodOptions>& options) {
  CLI::Option* method =
      cmd->add_option("--method", options->method,
                      "Spectrum algorithm: direct (exact sum), nufft (type-1 NUFFT within --tolerance), auto (the "
                      "cheaper of the two that meets --tolerance, by the cost model)")
          ->capture_default_str();
  CLI::Option* tolerance = cmd->add_option("--tolerance", options->tolerance,
                                           "NUFFT accuracy eps: |S - S_direct| <= 10 eps (fp32 down to 1e-6, fp64 "
                                           "down to 1e-12; default: that finest one)");
  CLI::Option* upsampling =
      cmd->add_option("--upsampling", options->upsampling,
                      "NUFFT fine grid nf/K: 2, 1.25 (a smaller grid, a wider kernel; fp32 down to eps 1e-4) or auto "
                      "(the cheaper by the cost model)")
          ->capture_default_str();
  CLI::Option* costModel =
      cmd->add_option("--cost-model", options->costModel,
                      "bench.json of this device (stochspec bench) whose fitted constants --method auto uses "
                      "(default: the built-in lavapipe ones)")
          ->check(CLI::ExistingFile);
  return {method, tolerance, upsampling, costModel};
}

void applyMethodOptions(const MethodOptions& options, SpectrumOptions& spectrum) {
  spectrum.method = parseMethod(options.method);
  spectrum.upsampling = parseUpsampling(options.upsampling);
  const bool fp64 = spectrum.precision == Precision::fp64;
  spectrum.tolerance =
      std::isnan(options.tolerance) ? (fp64 ? kNufftMinTolerance64 : kNufftMinTolerance32) : options.tolerance;
  if (!options.costModel.empty())
    spectrum.costModel = std::make_shared<const CostModel>(readCostModel(options.costModel));
  if (spectrum.method == Method::direct) return;
  if (spectrum.precision == Precision::naive32) {
    if (spectrum.method == Method::nufft)
      throw Error(Exit::usage, "--method nufft has no naive32 variant (use exact32, exact32-acc64 or fp64)");
    return;  // auto: the direct sum (chooseMethod)
  }
  // Validates ε, then the σ asked for in an arithmetic the mode allows.
  makeNufftPlan(spectrum.tolerance, 2, 1, fp64, Upsampling::two);
  chooseNufftArithmetic(precisionName(spectrum.precision), spectrum.upsampling, spectrum.tolerance, 2, 1,
                        builtinCostModel());
}

}  // namespace stochspec
