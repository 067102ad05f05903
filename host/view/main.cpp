// stochspec-view: the window of `stochspec view` (host/app/cmd_view.cpp execs it).
#include <cstdio>

#include "app/options.h"
#include "common/error.h"
#include "io/atomic_file.h"
#include "io/experiment.h"
#include "io/manifest.h"
#include "view/viewer.h"
#include "view_shared.h"

int main(int argc, char** argv) {
  using namespace stochspec;
  installSignalCleanup();
  setCommandLine(argc, argv);
  CLI::App app{"stochspec view: watch spectra converge live, or show saved spectra (docs/view.md)"};
  app.footer(view::kKeyHelp);
  vk::ContextOptions context;
  view::ViewOptions o;
  std::string key = "jitter", precision = precisionName(Precision::exact32acc64), size = "1024x768", show = "1";
  auto out = std::make_shared<std::string>(outputRoot() + "/view");
  long long n = 1024, k = 512, m = 0;
  std::vector<std::string> files;
  app.add_option("--device", context.device, "Vulkan device: index or name substring (see `stochspec devices`)");
  app.add_flag("--validate", context.validation, "Enable the Vulkan validation layer (also STOCHSPEC_VALIDATION=1)");
  app.add_option("-s,--sampler", key, "Sampler key, e.g. jitter, gjitter:0.1, poisson")->capture_default_str();
  app.add_option("-n,--points", n, "Points per realization")->check(inBound(kPointsBound))->capture_default_str();
  app.add_option("-m,--realizations", m, "Stop at M realizations (0 = keep accumulating)")
      ->check(inBound({"the realizations", 0, kRealizationsBound.hi}))
      ->capture_default_str();
  app.add_option("-r,--resolution", k, "Frequency grid K×K (even)")->check(inBound(kGridBound))->capture_default_str();
  app.add_option("--seed", o.run.seed, "Seed of the counter-based random numbers")
      ->check(inBound(kSeedBound))
      ->default_val(1u);
  app.add_option("--precision", precision, "Precision mode: naive32, exact32, exact32-acc64, fp64")
      ->capture_default_str();
  auto method = std::make_shared<MethodOptions>();
  addMethodOptions(&app, method);
  app.add_option("--show", show, "Statistic shown first: 1 periodogram, 2 |<S>|, 3 N V(S), 4 points")
      ->check(CLI::IsMember({"1", "2", "3", "4"}))
      ->capture_default_str();
  app.add_option("--size", size, "Window size WxH")->capture_default_str();
  app.add_option("--script", o.script, "Timed key events to play (docs/view.md)")->check(CLI::ExistingFile);
  addOutOption(&app, out, "Folder that `s` writes to")->capture_default_str();
  app.add_option("files", files, "Saved spectra (.exr from `spectrum` or `run`) to show instead of a live run")
      ->check(CLI::ExistingFile);
  if (const std::optional<int> code = parseCommandLine(app, argc, argv)) return *code;
  try {
    if (std::sscanf(size.c_str(), "%dx%d", &o.width, &o.height) != 2 || o.width < 64 || o.height < 64 ||
        o.width > 8192 || o.height > 8192)
      throw Error(Exit::usage, "--size: expected WxH with sides in [64, 8192], got '" + size + "'");
    o.run.spec = parseSamplerKey(key);
    validatePointCount(o.run.spec, n);
    validateGrid(k, m > 0 ? m : 2);
    o.run.n = int(n);
    o.spectrum.k = int(k);
    o.spectrum.precision = parsePrecision(precision);
    applyMethodOptions(*method, o.spectrum);
    o.target = int(m);
    o.show = std::uint32_t(show[0] - '1');
    o.outDir = *out;
    for (const std::string& f : files) o.files.push_back(f);
    return view::runViewer(context, o);
  } catch (const Error& e) {
    std::fprintf(stderr, "stochspec: %s\n", e.what());
    return int(e.code());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "stochspec: internal error: %s\n", e.what());
    return int(Exit::internal);
  }
}
