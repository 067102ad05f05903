// What a newcomer meets first, end to end through the binary: `run` dispatches every file kind, a file or flag of
// the wrong kind says what to run instead, verbs are suggested, --version and `help VERB` answer, M = 1 writes
// NaN variance with a warning, and --rings psa bins as PSA does.
#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "cli_harness.h"

namespace stochspec {
namespace {

class Newcomer : public CliTest {};

// Rows of a radial CSV: (radius, count, anisotropy text).
struct Ring {
  int radius = 0;
  long count = 0;
  std::string variance, anisotropy;
};
std::vector<Ring> rings(const fs::path& csv) {
  std::ifstream in(csv);
  std::vector<Ring> rows;
  for (std::string line; std::getline(in, line);) {
    if (line.empty() || line[0] == '#' || line.rfind("radius", 0) == 0) continue;
    std::vector<std::string> f;
    for (std::size_t a = 0, b; a <= line.size(); a = b + 1) {
      b = line.find(',', a);
      if (b == std::string::npos) b = line.size();
      f.push_back(line.substr(a, b - a));
    }
    rows.push_back({std::stoi(f[0]), std::stol(f[1]), f[4], f[5]});
  }
  return rows;
}

TEST_F(Newcomer, RunDispatchesTheoryAndIntegrationFilesByKind) {
  const fs::path fig11 = fs::path(STOCHSPEC_SOURCE_DIR) / "experiments" / "fig11.toml";
  const Outcome theory = run("run " + quoted(fig11) + " --no-plot" + outArg("theory"));
  ASSERT_EQ(theory.code, 0) << theory.err;
  EXPECT_TRUE(fs::is_regular_file(out_ / "theory" / "fig11.csv"));
  const fs::path integration = write("conv.toml", R"(name = "conv"
kind = "convergence"
strategies = ["random", "jitter"]
integrands = ["I"]
n = [16, 64, 256]
realizations = 4
instances = 2
)");
  const Outcome r = run("run " + quoted(integration) + " --no-plot" + outArg("integration"));
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(fs::is_regular_file(out_ / "integration" / "conv.csv"));
}

// run takes --method/--tolerance for what computes spectra (spectrum lists, theory's fig4) and refuses them
// for files that compute none.
TEST_F(Newcomer, RunPassesTheSpectrumMethodOnAndRefusesItWhereNoSpectrumIsComputed) {
  const fs::path integration = write("conv.toml",
                                     "name = \"conv\"\nkind = \"convergence\"\nstrategies = "
                                     "[\"random\"]\nintegrands = [\"I\"]\nn = [16]\n"
                                     "realizations = 4\ninstances = 2\n");
  expectFailure("run " + quoted(integration) + " --method nufft" + outArg("x"), 2, "spectrum lists and theory");
  expectFailure("run " + quoted(fs::path(STOCHSPEC_SOURCE_DIR) / "experiments" / "fig11.toml") + " --tolerance 1e-3" +
                    outArg("y"),
                2, "computes no spectra");
  const fs::path list = write("list.toml",
                              "name = \"list\"\nk = 16\nn = 36\nrealizations = 2\n[[spectrum]]\n"
                              "sampler = \"jitter\"\n");
  const Outcome r = run("run " + quoted(list) + " --method nufft --tolerance 1e-3 --no-plot" + outArg("list"));
  ASSERT_EQ(r.code, 0) << r.err;
  const auto manifest = nlohmann::json::parse(readAll(out_ / "list" / "jitter.json"));
  EXPECT_EQ(manifest.at("config").at("method").at("used"), "nufft") << manifest.at("config").dump();
  EXPECT_EQ(manifest.at("config").at("method").at("tolerance").get<double>(), 1e-3);
}

// --upsampling (docs/nufft.md): validated before any work, the σ asked for is what runs and the manifest says so.
TEST_F(Newcomer, UpsamplingIsValidatedAndRecorded) {
  expectFailure("spectrum -s jitter -n 36 -m 2 -r 16 --method nufft --upsampling 1.5" + outArg("a"), 2,
                "unknown upsampling '1.5'");
  // exact32's NUFFT is fp32, which σ = 1.25 takes only down to 1e-4; exact32-acc64 (the default) runs it in fp64.
  expectFailure(
      "spectrum -s jitter -n 36 -m 2 -r 16 --precision exact32 --method nufft --tolerance 1e-6 "
      "--upsampling 1.25" +
          outArg("b"),
      2, "--upsampling 1.25 does not reach --tolerance 1e-06");
  EXPECT_FALSE(fs::exists(out_ / "b" / "jitter.json"));
  const Outcome mixed =
      run("spectrum -s jitter -n 36 -m 2 -r 16 --method nufft --tolerance 1e-6 --upsampling 1.25" + outArg("d"));
  ASSERT_EQ(mixed.code, 0) << mixed.err;
  const auto nufft = nlohmann::json::parse(readAll(out_ / "d" / "jitter.json")).at("config").at("method").at("nufft");
  EXPECT_EQ(nufft.at("fft"), "VkFFT fp64") << nufft.dump();
  EXPECT_NE(nufft.at("arithmetic_why").get<std::string>().find("fp32 does not reach eps"), std::string::npos)
      << nufft.dump();
  const Outcome r =
      run("spectrum -s jitter -n 36 -m 2 -r 16 --method nufft --tolerance 1e-3 --upsampling 1.25" + outArg("c"));
  ASSERT_EQ(r.code, 0) << r.err;
  const auto method = nlohmann::json::parse(readAll(out_ / "c" / "jitter.json")).at("config").at("method");
  EXPECT_EQ(method.at("nufft").at("upsampling").get<double>(), 1.25) << method.dump();
  EXPECT_EQ(method.at("nufft").at("fine_grid").get<int>(), 20) << "1.25 * 16, 7-smooth";
  EXPECT_NE(method.at("why").get<std::string>().find("sigma = 1.25 asked for"), std::string::npos) << method.dump();
}

TEST_F(Newcomer, AFileForAnotherVerbSaysWhatToRunInstead) {
  const fs::path fig2 = fs::path(STOCHSPEC_SOURCE_DIR) / "experiments" / "fig2.toml";
  const fs::path fig6 = fs::path(STOCHSPEC_SOURCE_DIR) / "experiments" / "fig6.toml";
  const fs::path fig7 = fs::path(STOCHSPEC_SOURCE_DIR) / "experiments" / "fig7.toml";
  expectFailure("theory " + quoted(fig2) + outArg(), 2, "is a spectrum experiment, not for `theory`: run it with");
  expectFailure("render " + quoted(fig6) + outArg(), 2, "is an integration experiment, not for `render`");
  expectFailure("render " + quoted(fig7) + " --explain", 2, "--explain does not apply to a render sheet");
  expectFailure("render " + quoted(fig7) + " --spp 4" + outArg(), 2, "--spp does not apply to a render sheet");
  expectFailure("integrate " + quoted(fig6) + " -n 16" + outArg(), 2, "--points does not apply to an experiment file");
  const fs::path fig4 = fs::path(STOCHSPEC_SOURCE_DIR) / "experiments" / "fig4.toml";
  expectFailure("run " + quoted(fig4) + " --shard 0/2" + outArg(), 2, "--shard applies to spectrum lists only");
  expectFailure("run " + quoted(fig6) + " --shard 0/2 --keep-state" + outArg(), 2,
                "--keep-state applies to spectrum lists (integration files take all but --keep-state)");
  const fs::path odd = write("odd.toml", "name = \"odd\"\n");
  expectFailure("run " + quoted(odd) + outArg(), 2, "odd.toml:1: cannot tell what this file describes");
  EXPECT_EQ(outputFiles(), 0u);
}

TEST_F(Newcomer, VersionHelpAndVerbSuggestions) {
  const Outcome version = run("--version");
  EXPECT_EQ(version.code, 0);
  EXPECT_EQ(version.out.rfind("stochspec " STOCHSPEC_VERSION "\ndata: ", 0), 0u) << version.out;
  const Outcome help = run("help integrate");
  EXPECT_EQ(help.code, 0);
  EXPECT_NE(help.out.find("--instances"), std::string::npos) << help.out;
  expectFailure("help spectrun", 2, "did you mean 'spectrum'?");
  expectFailure("rnu x.toml", 2, "unknown verb 'rnu'; did you mean 'run'?");
}

TEST_F(Newcomer, OneRealizationWritesNanVarianceWithAWarning) {
  const Outcome r = run("spectrum -s jitter -n 64 -m 1 -r 16" + outArg());
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.err.find("warning: jitter: M = 1, so the variance of the spectrum is undefined"), std::string::npos)
      << r.err;
  for (const Ring& ring : rings(out_ / "jitter.radial.csv")) EXPECT_EQ(ring.variance, "nan") << ring.radius;
}

TEST_F(Newcomer, PsaRingsAreFloorBinsAndRingZeroHasNoAnisotropy) {
  expectFailure("spectrum -s random --rings square" + outArg(), 2, "--rings takes centred or psa");
  const Outcome r = run("spectrum -s random -n 64 -m 2 -r 16 --rings psa" + outArg());
  ASSERT_EQ(r.code, 0) << r.err;
  const auto psa = rings(out_ / "random.radial.csv");
  ASSERT_EQ(psa.size(), 8u);
  // |ω| ∈ [r, r + 1) on the integer grid, counted here independently.
  for (const Ring& ring : psa) {
    long expected = 0;
    for (int wy = -8; wy < 8; ++wy)
      for (int wx = -8; wx < 8; ++wx) expected += long(std::floor(std::sqrt(double(wx * wx + wy * wy)))) == ring.radius;
    EXPECT_EQ(ring.count, expected) << ring.radius;
  }
  EXPECT_EQ(psa[0].anisotropy, "nan");
  const auto manifest = nlohmann::json::parse(readAll(out_ / "random.json"));
  EXPECT_EQ(manifest["config"]["rings"], "psa");
}

}  // namespace
}  // namespace stochspec
