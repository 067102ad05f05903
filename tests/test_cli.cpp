// The stochspec binary as users and scripts drive it: outputs and manifests of `spectrum` and `run`, the
// points dump, `devices`, `--help`, and for bad input the documented exit code, a one-line `stochspec: `
// message and no output file.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "cli_harness.h"
#include "io/experiment.h"
#include "io/spectrum_files.h"
#include "samplers/cpu_samplers.h"

namespace stochspec {
namespace {

class Cli : public CliTest {};

// ---- spectrum
// ----------------------------------------------------------------------------------------------

TEST_F(Cli, SpectrumWritesExrCsvAndManifest) {
  const Outcome r = run("spectrum -s jitter -n 64 -m 3 -r 64" + outArg());
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.err.find("validation"), std::string::npos) << r.err;
  for (const char* name : {"jitter.exr", "jitter.radial.csv", "jitter.json"})
    EXPECT_TRUE(fs::is_regular_file(out_ / name)) << name;
  EXPECT_EQ(outputFiles(), 3u);  // no temporary or probe file left behind

  const auto m = nlohmann::json::parse(readAll(out_ / "jitter.json"));
  EXPECT_NE(m["device"]["name"].get<std::string>().find("llvmpipe"), std::string::npos) << m["device"];
  EXPECT_FALSE(m["device"]["driver"].get<std::string>().empty());
  EXPECT_NE(m["normalization"].get<std::string>().find("(1/N)"), std::string::npos) << m["normalization"];
  EXPECT_GT(m["timings"]["spectrum_ms_per_realization"].get<double>(), 0.0);
  EXPECT_TRUE(m["check"]["passed"].get<bool>()) << m["check"];
  EXPECT_EQ(m["sampler"]["key"], "jitter");
  EXPECT_EQ(m["sampler"]["n"], 64);
  EXPECT_EQ(m["sampler"]["seed"], 1);
  EXPECT_EQ(m["config"]["k"], 64);
  EXPECT_EQ(m["config"]["realizations"], 3);
  EXPECT_FALSE(m["tool"]["version"].get<std::string>().empty());

  // The EXR holds the K×K statistics with the DESIGN normalization (DC = 1).
  const SpectrumStats s = readSpectrumExr(out_ / "jitter.exr");
  EXPECT_EQ(s.k, 64);
  EXPECT_EQ(s.n, 64);
  EXPECT_EQ(s.realizations, 3);
  EXPECT_NEAR(s.meanRe[s.index(0, 0)], 1.0, 1e-6);
  EXPECT_NEAR(s.periodogram[s.index(0, 0)], 64.0, 1e-4);
  for (double v : s.variance) ASSERT_GE(v, 0.0);

  // Radial CSV: comment lines, the header, then one row per ring 0 … K/2 − 1.
  std::istringstream csv(readAll(out_ / "jitter.radial.csv"));
  std::string line;
  int rows = 0;
  bool header = false;
  while (std::getline(csv, line)) {
    if (line.rfind("#", 0) == 0) continue;
    if (!header) {
      EXPECT_EQ(line, "radius,count,periodogram,amplitude,variance,anisotropy_db");
      header = true;
      continue;
    }
    EXPECT_EQ(line.rfind(std::to_string(rows) + ",", 0), 0u) << line;
    ++rows;
  }
  EXPECT_TRUE(header);
  EXPECT_EQ(rows, 32);
}

TEST_F(Cli, DumpPointsWritesTheExactPointsOfEveryRealization) {
  const int n = 64, m = 3;
  const fs::path dump = dir_ / "points.txt";
  const Outcome r = run("spectrum -s jitter -n 64 -m 3 -r 16 --seed 9 --dump-points " + quoted(dump) + outArg());
  ASSERT_EQ(r.code, 0) << r.err;

  // UTK text: "x y" per point, "#" between realizations; each value must be exactly u·2⁻³².
  std::vector<std::vector<std::uint32_t>> blocks(1);
  std::istringstream in(readAll(dump));
  std::string line;
  while (std::getline(in, line)) {
    if (line == "#") {
      blocks.emplace_back();
      continue;
    }
    std::istringstream fields(line);
    double x = -1, y = -1;
    ASSERT_TRUE(fields >> x >> y) << line;
    for (double v : {x, y}) {
      ASSERT_TRUE(v >= 0 && v < 1) << line;
      ASSERT_EQ(v * 0x1p32, std::floor(v * 0x1p32)) << "not a multiple of 2^-32: " << line;
      blocks.back().push_back(std::uint32_t(v * 0x1p32));
    }
  }
  ASSERT_EQ(blocks.size(), std::size_t(m));
  SamplerRun twin;
  twin.spec = parseSamplerKey("jitter");
  twin.n = n;
  twin.seed = 9;
  const PointSet expected = generatePoints(twin, 0, m);
  for (int b = 0; b < m; ++b) {
    ASSERT_EQ(blocks[std::size_t(b)].size(), std::size_t(2 * n)) << "realization " << b;
    const std::vector<std::uint32_t> want(expected.xy.begin() + 2 * n * b, expected.xy.begin() + 2 * n * (b + 1));
    EXPECT_EQ(blocks[std::size_t(b)], want) << "realization " << b;
  }
}

TEST_F(Cli, BadCommandLinesAreUsageErrors) {
  const std::string out = outArg();
  expectFailure("spectrum -s nope -n 64 -m 3 -r 16" + out, 2, "nope");
  expectFailure("spectrum -s jitter -n 0 -m 3 -r 16" + out, 2);
  expectFailure("spectrum -s random --points=-4 -m 3 -r 16" + out, 2);
  expectFailure("spectrum -s jitter -n 250 -m 3 -r 16" + out, 2, "250");
  expectFailure("spectrum -s jitter -n 64 -m 0 -r 16" + out, 2);
  expectFailure("spectrum -s jitter -n 64 --realizations=-1 -r 16" + out, 2);
  expectFailure("spectrum -s jitter -n 64 -m 3 -r 63" + out, 2);
  expectFailure("spectrum -s jitter -n 64 -m 3 -r 0" + out, 2);
  expectFailure("spectrum -s jitter -n 64 -m 3 --resolution=-4" + out, 2);
  expectFailure("spectrum -s gjitter:-0.1 -n 64 -m 3 -r 16" + out, 2);
  expectFailure("spectrum -s gjitter -n 64 -m 3 -r 16" + out, 2);
  expectFailure("spectrum -s jitter -n 64 -m 3 -r 16 --precision fp16" + out, 2);
  expectFailure("spectrum -n 64" + out, 2);  // no sampler
  expectFailure("", 2);                      // no verb
  expectFailure("frobnicate", 2);
  EXPECT_FALSE(fs::exists(out_));
  // Checked against the device's limits once it is open (the output folder exists by then, empty): the direct
  // sum holds one realization's points in one buffer, and 9·10⁶ points (72 MB) exceed its 64 MiB. (Large grids
  // are computed in bands of rows instead, docs/nufft.md.)
  expectFailure("spectrum -s random -n 9000000 -m 1 -r 8 --method direct" + out, 2, "limits");
}

TEST_F(Cli, UnwritableOutputFolderIsAnOutputError) {
  const fs::path blocker = write("blocker", "a regular file\n");
  expectFailure("spectrum -s jitter -n 64 -m 3 -r 16 --out " + quoted(blocker / "sub"), 4);
  expectFailure("spectrum -s jitter -n 64 -m 3 -r 16 --out " + quoted(blocker), 4);
  expectFailure("spectrum -s jitter -n 64 -m 3 -r 16 --dump-points " + quoted(blocker / "p.txt") + outArg(), 4);
  EXPECT_EQ(readAll(blocker), "a regular file\n");
}

// ---- run
// ---------------------------------------------------------------------------------------------------

TEST_F(Cli, RunWritesEveryRunAndTheExperimentManifest) {
  // The plot script fails if called: --no-plot must skip it (exit 7 otherwise).
  write("fail.py", "import sys\nsys.exit(1)\n");
  const fs::path toml = write("small.toml", R"(name = "small"
k = 64
n = 64
realizations = 3
seed = 5
[[spectrum]]
sampler = "jitter"
[[spectrum]]
sampler = "random"
label = "white noise"
[plot]
script = "plot_radial"
)");
  const Outcome r = run("run " + quoted(toml) + " --plot-script " + quoted(dir_ / "fail.py") + " --no-plot" + outArg());
  ASSERT_EQ(r.code, 0) << r.err;
  for (const char* stem : {"jitter", "random"})
    for (const char* ext : {".exr", ".radial.csv", ".json"})
      EXPECT_TRUE(fs::is_regular_file(out_ / (std::string(stem) + ext))) << stem << ext;
  ASSERT_TRUE(fs::is_regular_file(out_ / "experiment.json"));
  EXPECT_EQ(outputFiles(), 7u);
  const auto ex = nlohmann::json::parse(readAll(out_ / "experiment.json"));
  EXPECT_EQ(ex["experiment"], "small");
  EXPECT_NE(ex["device"]["name"].get<std::string>().find("llvmpipe"), std::string::npos);
  ASSERT_EQ(ex["runs"].size(), 2u);
  EXPECT_EQ(ex["runs"][0]["sampler"], "jitter");
  EXPECT_EQ(ex["runs"][1]["sampler"], "random");
  EXPECT_EQ(ex["runs"][1]["label"], "white noise");
  for (const auto& run : ex["runs"]) {
    EXPECT_TRUE(run["check_passed"].get<bool>()) << run;
    EXPECT_TRUE(fs::is_regular_file(out_ / run["manifest"].get<std::string>())) << run;
  }
  const auto m = nlohmann::json::parse(readAll(out_ / "random.json"));
  EXPECT_EQ(m["config"]["k"], 64);
  EXPECT_EQ(m["config"]["realizations"], 3);
  EXPECT_EQ(m["sampler"]["seed"], 5);
  EXPECT_EQ(m["label"], "white noise");
}

TEST_F(Cli, FailingPlotScriptExitsSevenAfterWritingTheData) {
  write("fail.py", "import sys\nsys.exit(1)\n");
  const fs::path toml = write("plot.toml",
                              "name = \"plot\"\nk = 16\nn = 16\nrealizations = 2\n[[spectrum]]\nsampler = "
                              "\"jitter\"\n");
  // The user's own script runs because the command line names it.
  const Outcome r = run("run " + quoted(toml) + " --plot-script " + quoted(dir_ / "fail.py") + outArg());
  EXPECT_EQ(r.code, 7) << r.err;
  EXPECT_TRUE(fs::is_regular_file(out_ / "jitter.exr"));
  EXPECT_TRUE(fs::is_regular_file(out_ / "experiment.json"));
  EXPECT_FALSE(fs::exists(out_ / "plot.png"));
}

TEST_F(Cli, MalformedExperimentIsAnInputErrorNamingTheLine) {
  const fs::path toml = write("bad.toml", "name = \"bad\"\nk = 64\nn = = 64\n[[spectrum]]\nsampler = \"jitter\"\n");
  expectFailure("run " + quoted(toml) + " --no-plot" + outArg(), 3, toml.string() + ":3:");
}

TEST_F(Cli, ExperimentWithABadValueIsAUsageErrorNamingTheLine) {
  const fs::path toml = write("odd.toml", "name = \"odd\"\nk = 63\n[[spectrum]]\nsampler = \"jitter\"\n");
  expectFailure("run " + quoted(toml) + " --no-plot" + outArg(), 2, toml.string() + ":2:");
  const fs::path sampler = write("sampler.toml", "k = 64\n[[spectrum]]\nsampler = \"nope\"\n");
  expectFailure("run " + quoted(sampler) + " --no-plot" + outArg(), 2, sampler.string() + ":3:");
  expectFailure("run " + quoted(dir_ / "missing.toml") + outArg(), 3, "missing.toml");
}

TEST_F(Cli, TheFigure2ExperimentLoads) {
  const Experiment ex = loadExperiment(fs::path(STOCHSPEC_SOURCE_DIR) / "experiments" / "fig2.toml");
  EXPECT_EQ(ex.name, "fig2");
  EXPECT_EQ(ex.k, 512);
  ASSERT_EQ(ex.runs.size(), 6u);
  std::vector<std::string> keys;
  for (const ExperimentRun& r : ex.runs) {
    keys.push_back(r.sampler.spec.key);
    EXPECT_EQ(r.sampler.n, 256);  // the paper's Figure 2: N = 256, M = 20
    EXPECT_EQ(r.realizations, 20);
  }
  EXPECT_EQ(keys, (std::vector<std::string>{"random", "jitter", "poisson", "gjitter:0.1", "ujitter", "grid"}));
  EXPECT_TRUE(fs::is_regular_file(ex.plotScript)) << ex.plotScript;
}

// ---- devices, help
// -----------------------------------------------------------------------------------------

TEST_F(Cli, DevicesListsLavapipe) {
  const Outcome r = run("devices");
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("llvmpipe"), std::string::npos) << r.out;
}

TEST_F(Cli, HelpExitsZero) {
  const Outcome r = run("--help");
  EXPECT_EQ(r.code, 0) << r.err;
  for (const char* verb : {"spectrum", "run", "devices"}) EXPECT_NE(r.out.find(verb), std::string::npos) << verb;
  EXPECT_EQ(run("spectrum --help").code, 0);
}

}  // namespace
}  // namespace stochspec
