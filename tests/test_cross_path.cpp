// Results do not depend on which x86 CPU runs lavapipe. llvmpipe compiles shaders for the CPU it runs on (vector
// width, AVX, FMA, AVX-512), and LP_NATIVE_VECTOR_WIDTH and GALLIUM_OVERRIDE_CPU_CAPS reach its other code paths
// from one machine: the same commands under each path must write the same bytes (docs/determinism.md).
#include <set>
#include <string>
#include <vector>

#include "cli_harness.h"

namespace stochspec {
namespace {

struct CodePath {
  const char* name;
  const char* env;  // assignments for env(1)
};

// Native (256-bit vectors on an AVX2 or AVX-512 CPU), 128-bit vectors with the CPU's own instruction set, and
// SSE4.1 only: no AVX, no FMA.
constexpr CodePath kPaths[] = {{"native", ""},
                               {"128-bit vectors", "LP_NATIVE_VECTOR_WIDTH=128"},
                               {"SSE4.1 only", "GALLIUM_OVERRIDE_CPU_CAPS=sse4.1"}};

// A result file with the lines that name the device or the time removed: CSV comment lines ("# device: …").
std::string comparable(const fs::path& file) {
  std::string text = readAll(file);
  if (file.extension() != ".csv") return text;
  std::istringstream in(text);
  std::string line, kept;
  while (std::getline(in, line))
    if (line.rfind('#', 0) != 0) kept += line + '\n';
  return kept;
}

class CrossPath : public CliTest {
 protected:
  // Runs `stochspec --device llvmpipe ARGS` under every code path, ARGS with {out} replaced by a folder per path,
  // and expects every result file (manifests aside: they hold timings and the device name) to be equal.
  void expectSameBytesOnEveryPath(const std::string& args) {
    std::vector<fs::path> outs;
    ++calls_;
    for (const CodePath& path : kPaths) {
      const fs::path out = dir_ / ("run" + std::to_string(calls_)) / ("path" + std::to_string(outs.size()));
      std::string a = args;
      for (std::size_t at; (at = a.find("{out}")) != std::string::npos;) a.replace(at, 5, quoted(out));
      const Outcome r = runWithEnv(path.env, "--device llvmpipe " + a);
      ASSERT_EQ(r.code, 0) << path.name << ": stochspec " << a << "\n" << r.err;
      outs.push_back(out);
    }
    std::set<fs::path> files;
    for (const auto& e : fs::recursive_directory_iterator(outs[0]))
      if (e.is_regular_file() && e.path().extension() != ".json") files.insert(fs::relative(e.path(), outs[0]));
    ASSERT_FALSE(files.empty()) << args;
    for (std::size_t p = 1; p < outs.size(); ++p)
      for (const fs::path& f : files) {
        ASSERT_TRUE(fs::exists(outs[p] / f)) << kPaths[p].name << " did not write " << f;
        EXPECT_TRUE(comparable(outs[0] / f) == comparable(outs[p] / f))
            << f << " differs between " << kPaths[0].name << " and " << kPaths[p].name << " (stochspec " << args << ")";
      }
  }

  Outcome runWithEnv(const std::string& env, const std::string& args) const {
    return run(args, env.empty() ? "" : "env " + env + " ");
  }

 private:
  int calls_ = 0;  // a fresh folder per call
};

// The overrides reach another code path: the device reports another vector width (an AVX2 or AVX-512 CPU
// natively uses 256 bits).
TEST_F(CrossPath, TheOverridesSelectAnotherCodePath) {
  const Outcome native = runWithEnv("", "devices");
  ASSERT_EQ(native.code, 0) << native.err;
  for (const CodePath& path : kPaths) {
    if (*path.env == 0) continue;
    const Outcome r = runWithEnv(path.env, "devices");
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_NE(r.out.find("llvmpipe (LLVM"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("128 bits"), std::string::npos) << path.name << ":\n" << r.out;
  }
}

TEST_F(CrossPath, EveryDeviceSamplerWritesTheSamePoints) {
  for (const char* key : {"random", "grid", "ujitter", "jitter", "gjitter:0.3", "bjitter:0.3", "ugjitter:0.5,0.25",
                          "rotgrid", "sobol.owen", "halton", "hammersley", "lhs"}) {
    SCOPED_TRACE(key);
    expectSameBytesOnEveryPath(std::string("points -s ") + key + " -n 256 -m 3 -o {out}/points.txt");
  }
}

TEST_F(CrossPath, SpectraAreTheSameInEveryAccurateMode) {
  for (const char* mode : {"exact32", "exact32-acc64", "fp64"}) {
    SCOPED_TRACE(mode);
    expectSameBytesOnEveryPath(std::string("spectrum -s gjitter:0.3 -n 256 -m 6 -r 64 --precision ") + mode +
                               " --out {out}");
  }
}

// The NUFFT path too: its spreading is int64 fixed point, and VkFFT's butterflies and the deconvolution come out
// the same under every code path (measured, not assumed: docs/determinism.md).
TEST_F(CrossPath, NufftSpectraAreTheSame) {
  for (const char* mode : {"exact32-acc64 --tolerance 1e-6", "fp64 --tolerance 1e-12"}) {
    SCOPED_TRACE(mode);
    expectSameBytesOnEveryPath(std::string("spectrum -s random -n 1000 -m 3 -r 64 --method nufft --keep-state "
                                           "--checkpoint-seconds 0 --precision ") +
                               mode + " --out {out}");
  }
}

TEST_F(CrossPath, IntegrationEstimatesAreTheSame) {
  for (const char* integrand : {"gauss", "zoneplate", "I"}) {
    SCOPED_TRACE(integrand);
    expectSameBytesOnEveryPath(std::string("integrate -s random,jitter,gjitter:0.25 --integrand ") + integrand +
                               " -n 64 -m 16 --instances 2 --no-plot --out {out}");
  }
}

TEST_F(CrossPath, RendersAreTheSame) {
  for (const char* scene : {"fig7-defocus", "fig8-soft-shadow", "fig9-motion-blur"}) {
    SCOPED_TRACE(scene);
    expectSameBytesOnEveryPath(std::string("render ") + STOCHSPEC_SOURCE_DIR + "/experiments/scenes/" + scene +
                               ".toml -s gjitter:0.25 --spp 4 --no-reference --out {out}");
  }
}

}  // namespace
}  // namespace stochspec
