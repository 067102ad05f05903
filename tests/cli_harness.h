// Shared by the CLI tests: runs the stochspec binary in a fresh temporary folder per test, with stdout, stderr
// and the exit code captured, and checks documented failures (exit code, one `stochspec: ` line, no output).
#pragma once

#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <utility>

#include "temp_dir.h"

namespace stochspec {

inline std::string readAll(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// `s` single-quoted for the shell.
inline std::string quoted(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

struct Outcome {
  int code = -1;
  std::string out, err;
};

class CliTest : public TempDirTest {
 protected:
  explicit CliTest(std::string prefix = "stochspec-test-") : TempDirTest(std::move(prefix)) {}

  void SetUp() override {
    TempDirTest::SetUp();
    fs::create_directories(dir_ / "logs");
    out_ = dir_ / "out";
  }

  // Runs `stochspec ARGS` with stdout and stderr captured in files outside the output folder; `prefix` goes
  // before the binary (e.g. "env VAR=value ").
  Outcome run(const std::string& args, const std::string& prefix = "") const {
    const fs::path o = dir_ / "logs" / "stdout", e = dir_ / "logs" / "stderr";
    const std::string command = prefix + quoted(STOCHSPEC_BINARY) + " " + args + " >" + quoted(o) + " 2>" + quoted(e);
    const int status = std::system(command.c_str());
    return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, readAll(o), readAll(e)};
  }

  // Files (recursively) in the output folder; 0 when it does not exist.
  std::size_t outputFiles() const {
    if (!fs::exists(out_)) return 0;
    std::size_t n = 0;
    for (const auto& e : fs::recursive_directory_iterator(out_)) n += e.is_regular_file();
    return n;
  }

  // A documented failure: exit code, one stderr line "stochspec: …", nothing written.
  void expectFailure(const std::string& args, int code, const std::string& mustContain = "") const {
    SCOPED_TRACE("stochspec " + args);
    const Outcome r = run(args);
    EXPECT_EQ(r.code, code) << r.err;
    EXPECT_EQ(r.err.rfind("stochspec: ", 0), 0u) << r.err;
    EXPECT_FALSE(r.err.empty());
    EXPECT_EQ(r.err.find('\n'), r.err.size() - 1) << "stderr must be exactly one line:\n" << r.err;
    if (!mustContain.empty()) {
      EXPECT_NE(r.err.find(mustContain), std::string::npos) << r.err;
    }
    EXPECT_EQ(outputFiles(), 0u);
  }

  std::string outArg() const { return " --out " + quoted(out_); }
  std::string outArg(const std::string& sub) const { return " --out " + quoted(out_ / sub); }

  fs::path out_;
};

}  // namespace stochspec
