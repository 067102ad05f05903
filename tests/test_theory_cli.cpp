// `stochspec theory` end to end on small files: the departure table on stdout and on disk, Figure 11's CSV and
// plot, a tiny Figure 4 on the device, the theory columns of `spectrum`, and bad files as documented errors.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "cli_harness.h"
#include "theory/theory_experiment.h"

namespace stochspec {
namespace {

// The header line of a CSV (the first line that is not a '#' comment).
std::string csvHeader(const fs::path& path) {
  std::ifstream in(path);
  for (std::string line; std::getline(in, line);)
    if (line.rfind('#', 0) != 0) return line;
  return "";
}

class TheoryCli : public CliTest {
 protected:
  TheoryCli() : CliTest("stochspec-theory-") {}

  fs::path write(const std::string& text) const { return CliTest::write("t.toml", text); }
  static fs::path experiment(const std::string& name) { return fs::path(STOCHSPEC_SOURCE_DIR) / "experiments" / name; }
};

TEST_F(TheoryCli, TheRepositorysExperimentsLoad) {
  const TheoryExperiment fig4 = loadTheoryExperiment(experiment("fig4.toml"));
  EXPECT_EQ(fig4.kind, "fig4");
  EXPECT_EQ(fig4.n, 256);
  EXPECT_EQ(fig4.sigmas.front(), 0.0);
  EXPECT_EQ(fig4Key(fig4, 0.25), "gjitter:0.25");
  EXPECT_FALSE(fig4.plotScript.empty());
  const TheoryExperiment fig11 = loadTheoryExperiment(experiment("fig11.toml"));
  EXPECT_EQ(fig11.kind, "fig11");
  EXPECT_EQ(fig11Points(fig11).size(), fig11.sigmas.size() * std::size_t(fig11.samples));
  EXPECT_EQ(loadTheoryExperiment(experiment("departures.toml")).thresholds, (std::vector<double>{0.01, 0.1}));
}

TEST_F(TheoryCli, DeparturesPrintsTheTableAndWritesCsvMarkdownAndManifest) {
  const Outcome r = run("theory " + quoted(experiment("departures.toml")) + outArg());
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.out.rfind("| eq |", 0), 0u) << r.out;
  EXPECT_NE(readAll(out_ / "departures.md").find(r.out), std::string::npos);
  EXPECT_EQ(csvHeader(out_ / "departures.csv"), "equation,offset,quantity,direction_deg,threshold,x,sigma_omega");
  const auto manifest = nlohmann::json::parse(readAll(out_ / "departures.json"));
  EXPECT_EQ(manifest["experiment"]["kind"], "departures");
  EXPECT_TRUE(manifest.contains("device") && manifest.contains("command") && manifest.contains("config"));
}

TEST_F(TheoryCli, Fig11WritesItsCsvAndPlot) {
  const Outcome r = run("theory " + quoted(experiment("fig11.toml")) + outArg());
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(fs::is_regular_file(out_ / "fig11.png"));
  EXPECT_NE(csvHeader(out_ / "fig11.csv").find("amplitude_ratio_exact,amplitude_ratio_paper"), std::string::npos);
  EXPECT_EQ(nlohmann::json::parse(readAll(out_ / "fig11.json"))["config"]["samples"], 256);
}

TEST_F(TheoryCli, TinyFig4MeasuresOnTheDeviceAndWritesEveryOutput) {
  const fs::path file = write(
      "kind = \"fig4\"\nname = \"tiny\"\nn = 16\nk = 16\nrealizations = 8\nsigmas = [0.0, 0.5]\n"
      "[plot]\nscript = \"plot_theory\"\n");
  const Outcome r = run("theory " + quoted(file) + outArg());
  ASSERT_EQ(r.code, 0) << r.err;
  for (const char* name : {"fig4.csv", "fig4.exr", "fig4.json", "tiny.png"})
    EXPECT_TRUE(fs::is_regular_file(out_ / name)) << name;
  const auto manifest = nlohmann::json::parse(readAll(out_ / "fig4.json"));
  EXPECT_TRUE(manifest["check"]["passed"].get<bool>());
  EXPECT_EQ(manifest["runs"].size(), 2u);
  EXPECT_EQ(manifest["paper_equations"]["variance"], 9);
  EXPECT_FALSE(manifest["device"]["name"].get<std::string>().empty());
  // 2 σ × 7 rings (1 … K/2 − 1) after the header.
  std::ifstream in(out_ / "fig4.csv");
  int rows = 0;
  for (std::string line; std::getline(in, line);) rows += line.rfind('#', 0) != 0;
  EXPECT_EQ(rows, 1 + 2 * 7);
}

// --method: fig4's measured spectra by the NUFFT, recorded per run with its kernel and grid.
TEST_F(TheoryCli, Fig4TakesTheSpectrumMethodAndRecordsIt) {
  const fs::path file = write("kind = \"fig4\"\nname = \"tiny\"\nn = 16\nk = 16\nrealizations = 4\nsigmas = [0.25]\n");
  // The closed-form kinds compute no spectra: the flags are refused there, before any output.
  expectFailure("theory " + quoted(experiment("departures.toml")) + " --method nufft" + outArg(), 2,
                "computes no spectra");
  expectFailure("theory " + quoted(file) + " --method fft" + outArg(), 2, "fft");
  const Outcome r = run("theory " + quoted(file) + " --method nufft --tolerance 1e-5" + outArg());
  ASSERT_EQ(r.code, 0) << r.err;
  const auto manifest = nlohmann::json::parse(readAll(out_ / "fig4.json"));
  EXPECT_EQ(manifest["config"]["method"], "nufft");
  EXPECT_EQ(manifest["config"]["tolerance"], 1e-5);
  ASSERT_EQ(manifest["runs"].size(), 1u);
  const auto& method = manifest["runs"][0]["method"];
  EXPECT_EQ(method["asked"], "nufft");
  EXPECT_EQ(method["used"], "nufft");
  EXPECT_EQ(method["tolerance"], 1e-5);
  EXPECT_GT(method["nufft"]["width"].get<int>(), 0);
  EXPECT_GE(method["nufft"]["fine_grid"].get<int>(), 16);
  EXPECT_TRUE(manifest["runs"][0]["check"]["passed"].get<bool>()) << manifest["runs"][0]["check"];
}

TEST_F(TheoryCli, SpectrumOfAJitteredGridCarriesTheTheoryColumns) {
  ASSERT_EQ(run("spectrum -s gjitter:0.25 -n 64 -m 4 -r 32" + outArg()).code, 0);
  EXPECT_EQ(csvHeader(out_ / "gjitter_0.25.radial.csv"),
            "radius,count,periodogram,amplitude,variance,anisotropy_db,theory_amplitude,theory_variance");
  ASSERT_EQ(run("spectrum -s random -n 64 -m 4 -r 32" + outArg()).code, 0);
  EXPECT_EQ(csvHeader(out_ / "random.radial.csv"), "radius,count,periodogram,amplitude,variance,anisotropy_db");
}

TEST_F(TheoryCli, BadFilesAreDocumentedErrorsWithNoOutput) {
  Outcome r = run("theory " + quoted(write("kind = \"fig4\"\nsigmas = [0.5, 0.1]\n")) + outArg());
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find("t.toml:2:"), std::string::npos) << r.err;
  r = run("theory " + quoted(write("kind = [\n")) + outArg());
  EXPECT_EQ(r.code, 3) << r.err;
  EXPECT_FALSE(fs::exists(out_));
}

}  // namespace
}  // namespace stochspec
