// Experiment files: what a valid file yields, and for each kind of mistake the exit code and the `file:line:`
// that points the user at the offending line. (experiments/fig2.toml is checked in test_cli.cpp, which knows
// the source folder.)
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "common/error.h"
#include "common/limits.h"
#include "io/experiment.h"
#include "io/toml_fields.h"
#include "temp_dir.h"

namespace stochspec {
namespace {

class ExperimentTest : public TempDirTest {
 protected:
  // Loads `text` and expects Error(code) whose message starts with "<file>:<line>:" for one of `lines`.
  std::string expectError(const std::string& text, Exit code, std::initializer_list<long> lines) const {
    const fs::path path = write("e.toml", text);
    try {
      loadExperiment(path);
      ADD_FAILURE() << "expected an Error for:\n" << text;
    } catch (const Error& e) {
      const std::string message = e.what();
      EXPECT_EQ(e.code(), code) << message;
      bool named = false;
      for (long line : lines) named = named || message.rfind(path.string() + ":" + std::to_string(line) + ": ", 0) == 0;
      EXPECT_TRUE(named) << "wrong or missing file:line in: " << message;
      EXPECT_EQ(message.find('\n'), std::string::npos) << message;  // one line on stderr
      return message;
    }
    return "";
  }
};

TEST_F(ExperimentTest, ValidFile) {
  const fs::path path = write("fig.toml", R"(name = "small"
description = "two runs"
k = 64
n = 64
realizations = 3
seed = 7

[[spectrum]]
sampler = "random"
label = "white noise"

[[spectrum]]
sampler = "gjitter:0.25"
n = 100
realizations = 5

[plot]
script = "plot_radial"
)");
  const Experiment ex = loadExperiment(path);
  EXPECT_EQ(ex.file, path);
  EXPECT_EQ(ex.name, "small");
  EXPECT_EQ(ex.description, "two runs");
  EXPECT_EQ(ex.k, 64);
  ASSERT_EQ(ex.runs.size(), 2u);
  EXPECT_EQ(ex.runs[0].sampler.spec.family, Family::random);
  EXPECT_EQ(ex.runs[0].sampler.n, 64);
  EXPECT_EQ(ex.runs[0].sampler.seed, 7u);
  EXPECT_EQ(ex.runs[0].realizations, 3);
  EXPECT_EQ(ex.runs[0].label, "white noise");
  EXPECT_EQ(ex.runs[0].stem, "random");
  EXPECT_EQ(ex.runs[1].sampler.spec.family, Family::gjitter);
  EXPECT_EQ(ex.runs[1].sampler.spec.sigma, 0.25);
  EXPECT_EQ(ex.runs[1].sampler.n, 100);  // per-run overrides
  EXPECT_EQ(ex.runs[1].realizations, 5);
  EXPECT_EQ(ex.runs[1].sampler.seed, 7u);
  EXPECT_EQ(ex.runs[1].label, "gjitter:0.25");            // the label defaults to the key
  EXPECT_EQ(ex.runs[1].stem, "gjitter_0.25");             // file-name safe
  EXPECT_EQ(ex.plotScript.filename(), "plot_radial.py");  // the suite's own, by name
  EXPECT_TRUE(fs::is_regular_file(ex.plotScript)) << ex.plotScript;
  EXPECT_EQ(ex.plotTitle, "small");
}

TEST_F(ExperimentTest, Defaults) {
  const Experiment ex = loadExperiment(write("defaults.toml", "[[spectrum]]\nsampler = \"jitter\"\n"));
  EXPECT_EQ(ex.name, "defaults");  // the file's stem
  EXPECT_EQ(ex.k, 512);
  ASSERT_EQ(ex.runs.size(), 1u);
  EXPECT_EQ(ex.runs[0].sampler.n, 256);
  EXPECT_EQ(ex.runs[0].realizations, 20);
  EXPECT_EQ(ex.runs[0].sampler.seed, 1u);
  EXPECT_TRUE(ex.plotScript.empty());
}

TEST_F(ExperimentTest, SyntaxErrorNamesItsLine) {
  expectError("name = \"x\"\nk = 64\nn = = 3\n[[spectrum]]\nsampler = \"jitter\"\n", Exit::input, {3});
  expectError("k = 64\n[[spectrum]]\nsampler = \"jitter\n", Exit::input, {3});  // unterminated string
}

TEST_F(ExperimentTest, MissingFileIsAnInputError) {
  try {
    loadExperiment(dir_ / "missing.toml");
    FAIL() << "expected an Error";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), Exit::input);
    EXPECT_NE(std::string(e.what()).find("missing.toml"), std::string::npos) << e.what();
  }
}

TEST_F(ExperimentTest, UnknownSamplerNamesTheSamplerLine) {
  const std::string message = expectError(
      "k = 64\nn = 64\n[[spectrum]]\nsampler = \"random\"\n[[spectrum]]\nlabel = \"x\"\nsampler = \"nope\"\n",
      Exit::usage, {7});
  EXPECT_NE(message.find("nope"), std::string::npos) << message;
  expectError("k = 64\n[[spectrum]]\nsampler = \"gjitter:-1\"\n", Exit::usage, {3});
}

TEST_F(ExperimentTest, NonSquarePointCountForJitter) {
  // Either the line of the offending run's sampler or the line of the count is a useful pointer.
  expectError("k = 64\nn = 250\n[[spectrum]]\nsampler = \"random\"\n[[spectrum]]\nsampler = \"jitter\"\n", Exit::usage,
              {6, 2});
  expectError("k = 64\n[[spectrum]]\nsampler = \"jitter\"\nn = 250\n", Exit::usage, {3, 4});
  expectError("k = 64\n[[spectrum]]\nsampler = \"random\"\nn = 0\n", Exit::usage, {3, 4});
}

TEST_F(ExperimentTest, ZeroRealizationsNamesTheRealizationsLine) {
  expectError("name = \"x\"\nk = 64\nn = 64\nrealizations = 0\n[[spectrum]]\nsampler = \"jitter\"\n", Exit::usage, {4});
  expectError("k = 64\n[[spectrum]]\nsampler = \"jitter\"\nrealizations = 0\n", Exit::usage, {3, 4});
}

TEST_F(ExperimentTest, BadGridSizeNamesTheKLine) {
  for (const char* k : {"63", "0", "-2", "16384"}) {
    SCOPED_TRACE(k);
    expectError("name = \"x\"\nk = " + std::string(k) + "\n[[spectrum]]\nsampler = \"jitter\"\n", Exit::usage, {2});
  }
}

TEST_F(ExperimentTest, WrongTypesNameTheirLine) {
  expectError("k = 64\nn = \"many\"\n[[spectrum]]\nsampler = \"jitter\"\n", Exit::usage, {2});
  expectError("k = 64.0\n[[spectrum]]\nsampler = \"jitter\"\n", Exit::usage, {1});
  expectError("k = 64\n[[spectrum]]\nsampler = 3\n", Exit::usage, {3});
  expectError("seed = -1\n[[spectrum]]\nsampler = \"jitter\"\n", Exit::usage, {1});
}

TEST_F(ExperimentTest, DuplicateSamplerNamesTheSecondOccurrence) {
  const std::string message = expectError(
      "k = 64\n[[spectrum]]\nsampler = \"jitter\"\n[[spectrum]]\nsampler = \"random\"\n[[spectrum]]\n"
      "sampler = \"jitter\"\n",
      Exit::usage, {7});
  EXPECT_NE(message.find("jitter"), std::string::npos) << message;
}

TEST_F(ExperimentTest, NoRunsIsAnError) { expectError("name = \"x\"\nk = 64\n", Exit::usage, {1, 2}); }

TEST_F(ExperimentTest, MissingPlotScriptNamesTheScriptLine) {
  const std::string message = expectError(
      "k = 64\n[[spectrum]]\nsampler = \"jitter\"\n[plot]\ntitle = \"t\"\nscript = \"nowhere.py\"\n", Exit::usage, {6});
  EXPECT_NE(message.find("nowhere.py"), std::string::npos) << message;
}

// An experiment file chooses among the suite's plot scripts by name: a path, even to one of them or to a script
// beside the file, is refused, so that opening a file never runs code it brings along.
TEST_F(ExperimentTest, PlotScriptsAreTheSuitesOwnByName) {
  write("mine.py", "print('not the suite')\n");
  const std::string runs = "k = 64\n[[spectrum]]\nsampler = \"jitter\"\n[plot]\n";
  for (const std::string script : {"mine.py", "mine", "plot_radial.py", "../experiments/plot_radial", "/bin/sh", ""}) {
    SCOPED_TRACE(script);
    const std::string message = expectError(runs + "script = \"" + script + "\"\n", Exit::usage, {5});
    EXPECT_NE(message.find("--plot-script"), std::string::npos) << message;
  }
  expectError(runs + "script = \"plot_radial\"\ncolour = \"red\"\n", Exit::usage, {6});
}

TEST_F(ExperimentTest, UnknownKeysNameTheirLine) {
  const std::string message =
      expectError("k = 64\nrealisations = 5000000\n[[spectrum]]\nsampler = \"jitter\"\n", Exit::usage, {2});
  EXPECT_NE(message.find("unknown key 'realisations'"), std::string::npos) << message;
  expectError("k = 64\n[[spectrum]]\nsampler = \"jitter\"\nrealisations = 3\n", Exit::usage, {4});
  expectError("k = 64\n[[spectrum]]\nsampler = \"jitter\"\n[extra]\nx = 1\n", Exit::usage, {4});
}

// Integers are range checked as the 64-bit values TOML holds, before anything narrows them.
TEST_F(ExperimentTest, IntegersAreCheckedBeforeNarrowing) {
  for (const char* line : {"n = 4294967552", "realizations = 4294967297", "k = 4294967808", "seed = 4294967296",
                           "seed = -1", "n = -4294967040"}) {
    SCOPED_TRACE(line);
    expectError(std::string(line) + "\n[[spectrum]]\nsampler = \"random\"\n", Exit::usage, {1});
  }
  const std::string message =
      expectError("realizations = 1000000000\n[[spectrum]]\nsampler = \"random\"\n", Exit::usage, {1});
  EXPECT_NE(message.find("10^8"), std::string::npos) << message;
  expectError("[[spectrum]]\nsampler = \"random\"\nn = 4294967552\n", Exit::usage, {3});
}

TEST_F(ExperimentTest, NamesArePlainFileNames) {
  for (const char* name : {"../../escaped-run", "a/b", "..", ".", "", "/tmp/x"}) {
    SCOPED_TRACE(name);
    const std::string message =
        expectError("name = \"" + std::string(name) + "\"\n[[spectrum]]\nsampler = \"random\"\n", Exit::usage, {1});
    EXPECT_NE(message.find("plain file name"), std::string::npos) << message;
  }
  EXPECT_EQ(loadExperiment(write("n.toml", "name = \"fig.2-b\"\n[[spectrum]]\nsampler = \"random\"\n")).name,
            "fig.2-b");
}

TEST_F(ExperimentTest, SamplerParametersAreBounded) {
  expectError("[[spectrum]]\nsampler = \"bjitter:1e12\"\nn = 16\n", Exit::usage, {2});
  expectError("[[spectrum]]\nsampler = \"ugjitter:0.5,1001\"\nn = 16\n", Exit::usage, {2});
  EXPECT_EQ(
      loadExperiment(write("s.toml", "[[spectrum]]\nsampler = \"gjitter:1000\"\nn = 16\n")).runs[0].sampler.spec.sigma,
      1000);
}

TEST_F(ExperimentTest, AFolderIsAnInputError) {
  fs::create_directories(dir_ / "folder.toml");
  try {
    loadExperiment(dir_ / "folder.toml");
    FAIL() << "expected an Error";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), Exit::input);
    EXPECT_NE(std::string(e.what()).find("is a directory"), std::string::npos) << e.what();
  }
}

// The layer itself: each read checks type, range and finiteness and names the line of what is wrong.
TEST(TomlFields, TypedReadsNameTheLineOfWhatIsWrong) {
  const toml::table t = toml::parse(
      "big = 4294967552\nneg = -1\ntext = \"100000\"\nnan = nan\ninf = -inf\nok = 7\nx = 0.5\n"
      "mixed = [1, \"two\"]\nfrac = [1, 2.5]\nflag = 1\nname = \"a/b\"\n");
  const TomlFields f(t, "f.toml", "the test");
  auto messageOf = [](auto&& read) -> std::string {
    try {
      read();
    } catch (const Error& e) {
      EXPECT_EQ(e.code(), Exit::usage);
      return e.what();
    }
    return "";
  };
  EXPECT_EQ(messageOf([&] { f.integer("big", 0, kPointsBound); }),
            "f.toml:1: 'big' must be in [1, 2^24] (got 4294967552)");
  EXPECT_EQ(messageOf([&] { f.integer("neg", 0, kSeedBound); }), "f.toml:2: 'neg' must be in [0, 2^32 - 1] (got -1)");
  EXPECT_EQ(messageOf([&] { f.integer("text", 50); }), "f.toml:3: 'text' must be an integer");
  EXPECT_EQ(messageOf([&] { f.number("nan", 0); }), "f.toml:4: 'nan' must be finite (got nan)");
  EXPECT_EQ(messageOf([&] { f.number("inf", 0); }), "f.toml:5: 'inf' must be finite (got -inf)");
  EXPECT_EQ(messageOf([&] { f.number("x", 0, 1, 2); }), "f.toml:7: 'x' must be in [1, 2] (got 0.5)");
  EXPECT_EQ(messageOf([&] { f.array<std::string>("mixed"); }), "f.toml:8: 'mixed' must hold strings");
  EXPECT_EQ(messageOf([&] { f.integers("frac", kPointsBound); }), "f.toml:9: 'frac' must hold integers");
  EXPECT_EQ(messageOf([&] { f.boolean("flag", false); }), "f.toml:10: 'flag' must be true or false");
  EXPECT_NE(messageOf([&] { f.fileName("name", "x"); }).find("f.toml:11: 'name' must be a plain file name"),
            std::string::npos);
  EXPECT_EQ(messageOf([&] { f.onlyKeys({"big", "neg"}); }).rfind("f.toml:3: unknown key 'text' in the test", 0), 0u);
  EXPECT_EQ(f.integer("ok", 0, kPointsBound), 7);
  EXPECT_EQ(f.integer("absent", 256, kPointsBound), 256);
  EXPECT_EQ(f.number("x", 0), 0.5);
}

TEST(Limits, CheckedNamesTheBoundAndTheValue) {
  EXPECT_EQ(checked(kPointsBound, 1 << 24), 1 << 24);
  try {
    checked(kPointsBound, 4294967552LL, "'n'");
    FAIL() << "expected an Error";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), Exit::usage);
    EXPECT_STREQ(e.what(), "'n' must be in [1, 2^24] (got 4294967552)");
  }
  EXPECT_EQ(showBound(100000000), "10^8");
  EXPECT_EQ(showBound(8192), "8192");
  EXPECT_EQ(showBound(0xffffffffLL), "2^32 - 1");
  EXPECT_EQ(showBound(1000000000000000000LL), "10^18");  // the last power of ten, without overflowing past it
  EXPECT_EQ(showBound(9223372036854775807LL), "9223372036854775807");
  EXPECT_THROW(checkPointsInMemory("points", 4194304, 1000), Error);
  EXPECT_NO_THROW(checkPointsInMemory("points", 1 << 24, 4));
  EXPECT_THROW(checkPointsInMemory("points", 1 << 24, 1LL << 40), Error);  // N·M itself would not overflow-wrap
  EXPECT_THROW(checkFileName("'name'", "a/b"), Error);
  EXPECT_NO_THROW(checkFileName("'name'", "fig2"));
}

}  // namespace
}  // namespace stochspec
