// `stochspec measure` and `analyze --measures` end to end: the files and manifest, the same numbers as the
// library computes for the same points, and bad command lines as usage errors that write nothing.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "cli_harness.h"
#include "io/points_file.h"
#include "measures/measures.h"

namespace stochspec {
namespace {

class CliMeasures : public CliTest {};

// The data lines of a CSV (comments and the header skipped), split at commas.
std::vector<std::vector<std::string>> csvRows(const std::string& text, std::string* header = nullptr) {
  std::vector<std::vector<std::string>> rows;
  std::istringstream in(text);
  std::string line;
  bool seenHeader = false;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    if (!seenHeader) {
      seenHeader = true;
      if (header) *header = line;
      continue;
    }
    std::vector<std::string> cells;
    std::stringstream cs(line);
    std::string cell;
    while (std::getline(cs, cell, ',')) cells.push_back(cell);
    rows.push_back(cells);
  }
  return rows;
}

TEST_F(CliMeasures, MeasureWritesTheMeasuresOfThePointsThatPointsWrites) {
  const Outcome r = run("measure -s jitter -n 64 -m 3 --seed 5 --bins 20" + outArg());
  ASSERT_EQ(r.code, 0) << r.err;
  std::string header;
  const auto pcf = csvRows(readAll(out_ / "jitter.pcf.csv"), &header);
  EXPECT_EQ(header, "r,r_low,r_high,pairs,g,g_sd");
  ASSERT_EQ(pcf.size(), 20u);
  const auto disc = csvRows(readAll(out_ / "jitter.discrepancy.csv"), &header);
  EXPECT_EQ(header, "realization,l2star,centered,wraparound,symmetric,generalized");
  ASSERT_EQ(disc.size(), 3u);
  const auto mind = csvRows(readAll(out_ / "jitter.mindist.csv"), &header);
  EXPECT_EQ(header, "realization,min_distance,relative_radius");
  ASSERT_EQ(mind.size(), 3u);
  const auto manifest = nlohmann::json::parse(readAll(out_ / "jitter.measures.json"));
  EXPECT_EQ(manifest["config"]["measures"], "pcf,discrepancy,mindist");
  EXPECT_EQ(manifest["measures"]["pcf"]["bins"], 20);
  EXPECT_TRUE(manifest.contains("device"));

  // The same points through `points`, measured by the CPU twin: the same numbers, to the last digit printed.
  const fs::path file = dir_ / "pts.txt";
  ASSERT_EQ(run("points -s jitter -n 64 -m 3 --seed 5 -o " + quoted(file)).code, 0);
  MeasureOptions options;
  options.bins = 20;
  const MeasuresResult cpu = computeMeasuresCpu(readPoints(file), options);
  char buf[64];
  for (int i = 0; i < 3; ++i) {
    std::snprintf(buf, sizeof buf, "%.17g", cpu.discrepancy[0][std::size_t(i)]);
    EXPECT_EQ(disc[std::size_t(i)][1], buf);
    std::snprintf(buf, sizeof buf, "%.17g", cpu.minDistance[std::size_t(i)]);
    EXPECT_EQ(mind[std::size_t(i)][1], buf);
  }
  for (int b = 0; b < 20; ++b) EXPECT_EQ(pcf[std::size_t(b)][3], std::to_string(cpu.pcf.pairs[std::size_t(b)]));
}

TEST_F(CliMeasures, AnalyzeWritesTheMeasuresBesideTheSpectrum) {
  const fs::path file = write("pts.txt", "0.1 0.2\n0.3 0.4\n0.5 0.9\n#\n0.5 0.6\n0.7 0.8\n0.2 0.25\n");
  const Outcome r = run("analyze " + quoted(file) + " -r 8 --measures mindist,discrepancy" + outArg());
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(fs::exists(out_ / "pts.exr"));
  EXPECT_TRUE(fs::exists(out_ / "pts.discrepancy.csv"));
  EXPECT_TRUE(fs::exists(out_ / "pts.mindist.csv"));
  EXPECT_FALSE(fs::exists(out_ / "pts.pcf.csv"));
  const auto manifest = nlohmann::json::parse(readAll(out_ / "pts.measures.json"));
  EXPECT_EQ(manifest["config"]["measures"], "discrepancy,mindist");
  EXPECT_EQ(manifest["input"]["n"], 3);
}

TEST_F(CliMeasures, RunWritesTheMeasuresAnExperimentAsksFor) {
  const fs::path file = write("m.toml",
                              "name = \"m\"\nk = 8\nn = 16\nrealizations = 2\nmeasures = [\"mindist\", \"pcf\"]\n"
                              "pcf_bins = 10\n[[spectrum]]\nsampler = \"jitter\"\n[[spectrum]]\nsampler = \"random\"\n"
                              "measures = []\n[plot]\nscript = \"plot_pcf\"\n");
  const Outcome r = run("run " + quoted(file) + outArg());
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(csvRows(readAll(out_ / "jitter.pcf.csv")).size(), 10u);
  EXPECT_EQ(csvRows(readAll(out_ / "jitter.mindist.csv")).size(), 2u);
  EXPECT_FALSE(fs::exists(out_ / "jitter.discrepancy.csv"));
  EXPECT_TRUE(fs::exists(out_ / "random.json"));
  EXPECT_FALSE(fs::exists(out_ / "random.measures.json"));
  const auto manifest = nlohmann::json::parse(readAll(out_ / "experiment.json"));
  EXPECT_EQ(manifest["runs"][0]["measures_manifest"], "jitter.measures.json");
  EXPECT_GT(fs::file_size(out_ / "m.png"), 1000u);  // experiments/plot_pcf.py

  const fs::path bad = write("bad.toml",
                             "name = \"b\"\nk = 8\nn = 16\n[[spectrum]]\nsampler = \"jitter\"\n"
                             "measures = [\"pcf\", \"nope\"]\n");
  fs::remove_all(out_);
  expectFailure("run " + quoted(bad) + outArg(), 2, "bad.toml:6:");
}

TEST_F(CliMeasures, BadCommandLinesAreUsageErrorsThatWriteNothing) {
  expectFailure("measure -s jitter -n 64 -m 2 --measures pcf,spectrum" + outArg(), 2, "unknown measure 'spectrum'");
  expectFailure("measure -s jitter -n 64 -m 2 --bins 513" + outArg(), 2, "--bins");
  expectFailure("measure -s random -n 1 -m 2 --measures pcf" + outArg(), 2, "N >= 2");
  expectFailure("measure -s jitter -n 65 -m 2" + outArg(), 2);
  const fs::path file = write("pts.txt", "0.1 0.2\n0.3 0.4\n");
  expectFailure("analyze " + quoted(file) + " -r 8 --measures pcf,pcf" + outArg(), 2, "named twice");
}

}  // namespace
}  // namespace stochspec
