// Experiment files: what a valid file yields, and for each kind of mistake the exit code and the `file:line:`
// that points the user at the offending line. (experiments/fig2.toml is checked in test_cli.cpp, which knows
// the source folder.)
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "common/error.h"
#include "io/experiment.h"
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
  write("plot.py", "# a plot script\n");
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
script = "plot.py"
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
  EXPECT_EQ(ex.runs[1].label, "gjitter:0.25");  // the label defaults to the key
  EXPECT_EQ(ex.runs[1].stem, "gjitter_0.25");   // file-name safe
  EXPECT_EQ(ex.plotScript, dir_ / "plot.py");   // relative to the experiment file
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

}  // namespace
}  // namespace stochspec
