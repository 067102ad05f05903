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
      const Outcome a = run("analyze " + quoted(file) + " -r 32 --stem a" + outArg(name));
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
  const Outcome fromFile = run("analyze " + quoted(bin) + " -r 16 --stem f" + outArg("file"));
  ASSERT_EQ(fromFile.code, 0) << fromFile.err;
  const SpectrumStats want = readSpectrumExr(out_ / "file" / "f.exr");
  for (const fs::path& file : {bin, text}) {
    const std::string name = file.extension().string().substr(1);
    const Outcome in = run("analyze - -r 16" + outArg(name) + " < " + quoted(file));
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
  const Outcome r = run("analyze " + quoted(a) + " " + quoted(b) + " --format auto -r 16" + outArg());
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(outputFiles(), 3u);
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
  EXPECT_NE(readAll(out_ / "a.radial.csv").find("# input: " + a.string() + " (utk), "), std::string::npos);
  EXPECT_EQ(readSpectrumExr(out_ / "a.exr").realizations, 3);
}

TEST_F(CliPoints, WrapMakesOneTheSameAsZero) {
  const fs::path one = write("one.txt", "0.25 1\n1.0 0.5\n-0.25 0.125\n");
  const fs::path zero = write("zero.txt", "0.25 0\n0 0.5\n0.75 0.125\n");
  expectFailure("analyze " + quoted(one) + " -r 16" + outArg(), 3, one.string() + ":1: coordinate outside [0, 1)");
  ASSERT_EQ(run("analyze " + quoted(one) + " --wrap -r 16" + outArg()).code, 0);
  ASSERT_EQ(run("analyze " + quoted(zero) + " -r 16" + outArg()).code, 0);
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
  for (const char* option : {"--wrap", "--format", "--stem", "--resolution", "--out"})
    EXPECT_NE(analyze.out.find(option), std::string::npos) << option;
  const Outcome points = run("points --help");
  EXPECT_EQ(points.code, 0) << points.err;
  for (const char* option : {"--sampler", "--points", "--realizations", "--seed", "--output"})
    EXPECT_NE(points.out.find(option), std::string::npos) << option;
}

}  // namespace
}  // namespace stochspec
