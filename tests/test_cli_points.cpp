// `stochspec points` and `stochspec analyze` end to end: generated points analyzed from a file reproduce
// `spectrum` bit for bit; the wrap policy; bad point files are input errors (exit 3, one `stochspec: file:line:`
// line, no output file).
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "cli_harness.h"
#include "io/points_file.h"
#include "io/spectrum_files.h"

namespace stochspec {
namespace {

class CliPoints : public CliTest {};

void expectSameStats(const SpectrumStats& a, const SpectrumStats& b) {
  EXPECT_EQ(a.k, b.k);
  EXPECT_EQ(a.n, b.n);
  EXPECT_EQ(a.realizations, b.realizations);
  EXPECT_EQ(a.meanRe, b.meanRe);
  EXPECT_EQ(a.meanIm, b.meanIm);
  EXPECT_EQ(a.amplitude, b.amplitude);
  EXPECT_EQ(a.periodogram, b.periodogram);
  // Bit patterns, so that the NaN variance of M = 1 compares equal to itself.
  ASSERT_EQ(a.variance.size(), b.variance.size());
  EXPECT_EQ(std::memcmp(a.variance.data(), b.variance.data(), a.variance.size() * sizeof(double)), 0);
}

TEST_F(CliPoints, PointsThenAnalyzeReproducesSpectrumBitForBit) {
  // jitter comes from the device's sampler stage, poisson from the host: both must round-trip through files.
  for (const std::string key : {"jitter", "poisson"}) {
    SCOPED_TRACE(key);
    const Outcome s = run("spectrum -s " + key + " -n 64 -m 3 -r 32 --seed 9" + outArg("spectrum"));
    ASSERT_EQ(s.code, 0) << s.err;
    const SpectrumStats want = readSpectrumExr(out_ / "spectrum" / (key + ".exr"));
    for (const std::string name : {"pts.txt", "pts.bin"}) {
      const fs::path file = dir_ / (key + "-" + name);
      const Outcome p = run("points -s " + key + " -n 64 -m 3 --seed 9 -o " + quoted(file));
      ASSERT_EQ(p.code, 0) << p.err;
      const PointSet points = readPoints(file);
      EXPECT_EQ(points.n, 64);
      EXPECT_EQ(points.realizations, 3);
      const Outcome a = run("analyze " + quoted(file) + " -r 32 --stem a --no-plot" + outArg(name));
      ASSERT_EQ(a.code, 0) << a.err;
      expectSameStats(readSpectrumExr(out_ / name / "a.exr"), want);
    }
  }
}

// `-` is standard input, its format taken from its first bytes: the same spectrum as the file itself.
TEST_F(CliPoints, AnalyzeReadsStandardInputByItsContent) {
  const fs::path bin = dir_ / "p.bin", text = dir_ / "p.txt";
  ASSERT_EQ(run("points -s jitter -n 16 -m 2 -o " + quoted(bin)).code, 0);
  ASSERT_EQ(run("points -s jitter -n 16 -m 2 -o " + quoted(text)).code, 0);
  const Outcome fromFile = run("analyze " + quoted(bin) + " -r 16 --stem f --no-plot" + outArg("file"));
  ASSERT_EQ(fromFile.code, 0) << fromFile.err;
  const SpectrumStats want = readSpectrumExr(out_ / "file" / "f.exr");
  for (const fs::path& file : {bin, text}) {
    const std::string name = file.extension().string().substr(1);
    const Outcome in = run("analyze - -r 16 --no-plot" + outArg(name) + " < " + quoted(file));
    ASSERT_EQ(in.code, 0) << in.err;
    expectSameStats(readSpectrumExr(out_ / name / "stdin.exr"), want);
  }
  const Outcome sharded = run("analyze - -r 16 --shard 0/2" + outArg("shard") + " < " + quoted(bin));
  EXPECT_EQ(sharded.code, 2);
  EXPECT_NE(sharded.err.find("standard input cannot be sharded"), std::string::npos) << sharded.err;
}

TEST_F(CliPoints, AnalyzeWritesWhatSpectrumWritesNamingItsInputs) {
  const fs::path a = write("a.txt", "0.1 0.2\n0.3 0.4\n#\n0.5 0.6\n0.7 0.8\n");
  const fs::path b = write("b.txt", "2\n0.15 0.25\n0.35 0.45\n");
  const Outcome r = run("analyze " + quoted(a) + " " + quoted(b) + " --format auto -r 16 --no-plot" + outArg());
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(outputFiles(), 3u);
  // What several files mean is said, on stderr and in the manifest.
  EXPECT_NE(r.err.find("2 files taken as realizations of one point set, M = 3 in all"), std::string::npos) << r.err;
  for (const char* name : {"a.exr", "a.radial.csv", "a.json"}) EXPECT_TRUE(fs::is_regular_file(out_ / name)) << name;
  const auto m = nlohmann::json::parse(readAll(out_ / "a.json"));
  EXPECT_FALSE(m.contains("sampler"));
  ASSERT_EQ(m["input"]["files"].size(), 2u);
  EXPECT_EQ(m["input"]["files"][0]["path"], a.string());
  EXPECT_EQ(m["input"]["files"][0]["format"], "utk");
  EXPECT_EQ(m["input"]["files"][1]["format"], "psa");  // .txt opening with N alone
  EXPECT_TRUE(m["check"]["passed"].get<bool>()) << m["check"];
  EXPECT_EQ(m["config"]["k"], 16);
  EXPECT_EQ(m["config"]["realizations"], 3);
  EXPECT_EQ(m["input"]["n"], 2);
  EXPECT_EQ(m["input"]["wrap"], false);
  EXPECT_EQ(m["input"]["files_as"], "realizations of one point set");
  EXPECT_NE(readAll(out_ / "a.radial.csv").find("# input: " + a.string() + " (utk), "), std::string::npos);
  EXPECT_EQ(readSpectrumExr(out_ / "a.exr").realizations, 3);
}

// The radial CSV's data lines (its '#' comments name the command line, which differs).
std::string csvData(const fs::path& path) {
  std::istringstream in(readAll(path));
  std::string data;
  for (std::string line; std::getline(in, line);)
    if (line.rfind('#', 0) != 0) data += line + "\n";
  return data;
}

// --each: one spectrum per file, each file's realizations its own M, bitwise what analyzing it alone gives.
TEST_F(CliPoints, AnalyzeEachIsOneRunPerFileBitwise) {
  const fs::path a = dir_ / "a.txt", b = dir_ / "b.bin";
  ASSERT_EQ(run("points -s jitter -n 16 -m 3 --seed 4 -o " + quoted(a)).code, 0);
  ASSERT_EQ(run("points -s poisson -n 25 -m 2 --seed 5 -o " + quoted(b)).code, 0);
  const Outcome each =
      run("analyze " + quoted(a) + " " + quoted(b) + " --each -r 16 --no-plot --measures mindist" + outArg("each"));
  ASSERT_EQ(each.code, 0) << each.err;
  EXPECT_NE(each.err.find("2 files, one spectrum each (--each)"), std::string::npos) << each.err;
  for (const fs::path& file : {a, b}) {
    const std::string stem = file.stem().string();
    SCOPED_TRACE(stem);
    const Outcome alone = run("analyze " + quoted(file) + " -r 16 --no-plot" + outArg(stem));
    ASSERT_EQ(alone.code, 0) << alone.err;
    expectSameStats(readSpectrumExr(out_ / "each" / (stem + ".exr")), readSpectrumExr(out_ / stem / (stem + ".exr")));
    EXPECT_EQ(csvData(out_ / "each" / (stem + ".radial.csv")), csvData(out_ / stem / (stem + ".radial.csv")));
    const auto m = nlohmann::json::parse(readAll(out_ / "each" / (stem + ".json")));
    ASSERT_EQ(m["input"]["files"].size(), 1u);
    EXPECT_EQ(m["input"]["files"][0]["path"], file.string());
    EXPECT_EQ(m["input"]["files_as"], "one point set per file (--each)");
    EXPECT_EQ(m["config"]["realizations"], file == a ? 3 : 2);
    // Measures, too, are per file.
    const auto measures = nlohmann::json::parse(readAll(out_ / "each" / (stem + ".measures.json")));
    EXPECT_EQ(measures["input"]["files"][0]["path"], file.string());
  }
  EXPECT_EQ(readSpectrumExr(out_ / "each" / "b.exr").n, 25);
}

TEST_F(CliPoints, AnalyzeEachRefusesWhatHasNoMeaningPerFile) {
  const fs::path a = write("a.txt", "0.1 0.2\n#\n0.3 0.4\n"), b = write("b.txt", "0.5 0.6\n");
  fs::create_directories(dir_ / "sub");
  const fs::path a2 = write("sub/a.txt", "0.7 0.8\n");
  const std::string both = " " + quoted(a) + " " + quoted(b) + " --each -r 16";
  expectFailure("analyze" + both + " --stem s" + outArg(), 2, "--stem: not with --each");
  expectFailure("analyze" + both + " --shard 0/2" + outArg(), 2, "--shard: not with --each");
  expectFailure("analyze " + quoted(a) + " " + quoted(a2) + " --each -r 16" + outArg(), 2, "would both write a.*");
  // --split applies to each file: more parts than a file's realizations is refused for that file.
  expectFailure("analyze" + both + " --split 2" + outArg(), 2, "--split: 2 parts of 1 realizations");
}

// The report: a PNG of the points, the periodogram with its colour bar, radial power and anisotropy.
TEST_F(CliPoints, AnalyzeDrawsAReportUnlessNoPlot) {
  const fs::path file = dir_ / "pts.txt";
  ASSERT_EQ(run("points -s jitter -n 64 -m 4 -o " + quoted(file)).code, 0);
  const Outcome r = run("analyze " + quoted(file) + " -r 32" + outArg());
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.err.find("wrote " + (out_ / "pts.png").string()), std::string::npos) << r.err;
  const std::string png = readAll(out_ / "pts.png");
  ASSERT_GT(png.size(), 24u);
  EXPECT_EQ(png.substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8));
  EXPECT_EQ(png.substr(12, 4), "IHDR");
  auto be32 = [&png](std::size_t at) {
    std::uint32_t v = 0;
    for (std::size_t i = 0; i < 4; ++i) v = v << 8 | std::uint8_t(png[at + i]);
    return v;
  };
  EXPECT_GE(be32(16), 600u);  // width, 9.6 in at 80 dpi
  EXPECT_LE(be32(16), 1000u);
  EXPECT_GE(be32(20), 500u);  // height, 8.4 in
  EXPECT_LE(be32(20), 900u);
  const auto m = nlohmann::json::parse(readAll(out_ / "pts.json"));
  EXPECT_EQ(m["outputs"]["spectra_npy"], "pts.spectra.npy");
  EXPECT_EQ(m["outputs"]["points"], "pts.points.txt");
  EXPECT_EQ(outputFiles(), 6u);  // exr, radial csv, json, the report's points and spectra, png

  const Outcome none = run("analyze " + quoted(file) + " -r 32 --no-plot" + outArg("none"));
  ASSERT_EQ(none.code, 0) << none.err;
  EXPECT_FALSE(fs::exists(out_ / "none" / "pts.png"));
  EXPECT_FALSE(fs::exists(out_ / "none" / "pts.spectra.npy"));

  // Your own script gets OUT.png DIR STEM; one that fails is exit 7 with the data files written.
  const fs::path mine = write("mine.py",
                              "import sys\nopen(sys.argv[0] + '.args', 'w').write(' '.join(sys.argv[1:]))\n"
                              "sys.exit(1 if sys.argv[3] == 'fail' else 0)\n");
  const Outcome own = run("analyze " + quoted(file) + " -r 16 --plot-script " + quoted(mine) + outArg("own"));
  ASSERT_EQ(own.code, 0) << own.err;
  EXPECT_EQ(readAll(dir_ / "mine.py.args"),
            (out_ / "own" / "pts.png").string() + " " + (out_ / "own").string() + " pts");
  const Outcome failed =
      run("analyze " + quoted(file) + " -r 16 --stem fail --plot-script " + quoted(mine) + outArg("failed"));
  EXPECT_EQ(failed.code, 7) << failed.err;
  EXPECT_TRUE(fs::is_regular_file(out_ / "failed" / "fail.exr"));
  EXPECT_TRUE(fs::is_regular_file(out_ / "failed" / "fail.spectra.npy"));
}

TEST_F(CliPoints, WrapMakesOneTheSameAsZero) {
  const fs::path one = write("one.txt", "0.25 1\n1.0 0.5\n-0.25 0.125\n");
  const fs::path zero = write("zero.txt", "0.25 0\n0 0.5\n0.75 0.125\n");
  expectFailure("analyze " + quoted(one) + " -r 16" + outArg(), 3, one.string() + ":1: coordinate outside [0, 1)");
  ASSERT_EQ(run("analyze " + quoted(one) + " --wrap -r 16 --no-plot" + outArg()).code, 0);
  ASSERT_EQ(run("analyze " + quoted(zero) + " -r 16 --no-plot" + outArg()).code, 0);
  expectSameStats(readSpectrumExr(out_ / "one.exr"), readSpectrumExr(out_ / "zero.exr"));
  EXPECT_EQ(nlohmann::json::parse(readAll(out_ / "one.json"))["input"]["wrap"], true);
}

TEST_F(CliPoints, BadPointFilesAreInputErrors) {
  const std::string header = std::string("UTK!") + '\5' + std::string(3, '\0');
  const std::pair<fs::path, std::string> cases[] = {
      {write("nan.txt", "0.1 0.2\nnan 0.5\n"), ":2: NaN coordinate"},
      {write("cols.dat", "0.1 0.2\n0.3 0.4\n\n0.1 0.2 0.3\n"), ":4: expected 2 coordinates"},
      {write("word.txt", "0.1 zero\n"), ":1: cannot parse 'zero'"},
      {write("empty.txt", ""), ":1: no points"},
      {write("sizes.txt", "0.1 0.1\n#\n0.2 0.2\n0.3 0.3\n"), ":3: realization 2 has 2 points"},
      {write("psa.txt", "3\n0.1 0.1\n"), ":1: N = 3 but the file holds 1 points"},
      {write("magic.bin", "UTK?" + std::string(16, '\0')), ":0: not a UTK .bin file"},
      {write("short.bin", header + std::string("\1\0\0\0\1\0\0\0\2\0\0\0", 12)), ":20: truncated"},
      {write("odd.rps", "1234567"), ":0: truncated"},
  };
  for (const auto& [file, message] : cases)
    expectFailure("analyze " + quoted(file) + outArg(), 3, file.string() + message);
  expectFailure("analyze " + quoted(dir_ / "missing.txt") + outArg(), 3,
                "cannot read " + (dir_ / "missing.txt").string());
  EXPECT_FALSE(fs::exists(out_));  // input is read before the output folder is made
}

TEST_F(CliPoints, BadCommandLinesAreUsageErrors) {
  const fs::path good = write("good.txt", "0.5 0.5\n");
  expectFailure("analyze" + outArg(), 2, "files");
  expectFailure("analyze " + quoted(good) + " -r 15" + outArg(), 2, "even");
  expectFailure("analyze " + quoted(good) + " --format xyz" + outArg(), 2, "unknown point format 'xyz'");
  expectFailure("analyze " + quoted(good) + " --stem a/b" + outArg(), 2, "stem");
  const std::string o = " -o " + quoted(out_ / "p.txt");
  expectFailure("points -s nope -n 16 -m 2" + o, 2, "nope");
  expectFailure("points -s jitter -n 15 -m 2" + o, 2, "15");
  expectFailure("points -s jitter -n 16 -m 0" + o, 2, "M");
  expectFailure("points -s jitter -n 16 -m 2", 2, "output");
  const fs::path blocker = write("blocker", "a file\n");
  expectFailure("points -s jitter -n 16 -m 2 -o " + quoted(blocker / "p.txt"), 4, blocker.string());
}

TEST_F(CliPoints, HelpExitsZero) {
  const Outcome top = run("--help");
  EXPECT_EQ(top.code, 0);
  for (const char* verb : {"analyze", "points"}) EXPECT_NE(top.out.find(verb), std::string::npos) << verb;
  const Outcome analyze = run("analyze --help");
  EXPECT_EQ(analyze.code, 0) << analyze.err;
  for (const char* option : {"--wrap", "--format", "--stem", "--resolution", "--out", "--each", "--no-plot"})
    EXPECT_NE(analyze.out.find(option), std::string::npos) << option;
  const Outcome points = run("points --help");
  EXPECT_EQ(points.code, 0) << points.err;
  for (const char* option : {"--sampler", "--points", "--realizations", "--seed", "--output"})
    EXPECT_NE(points.out.find(option), std::string::npos) << option;
}

}  // namespace
}  // namespace stochspec
