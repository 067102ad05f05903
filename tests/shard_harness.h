// Shared by the shard tests (spectrum, run, analyze, integrate): the CLI harness plus writing a run's shards.
#pragma once

#include <signal.h>

#include <chrono>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "cli_harness.h"

namespace stochspec {

class ShardCliTest : public CliTest {
 protected:
  // `stem`: the output stem of the runs the tests shard most.
  explicit ShardCliTest(std::string stem) : stem_(std::move(stem)) {}

  // Writes shards i/n of `args` into `dir`; returns their files in shard order.
  std::vector<fs::path> shards(const std::string& args, int n, const fs::path& dir, std::string stem = "") const {
    if (stem.empty()) stem = stem_;
    std::vector<fs::path> files;
    for (int i = 0; i < n; ++i) {
      const Outcome r = run(args + " --shard " + std::to_string(i) + "/" + std::to_string(n) + " --out " + quoted(dir));
      EXPECT_EQ(r.code, 0) << r.err;
      files.push_back(dir / (stem + ".shard-" + std::to_string(i) + "-of-" + std::to_string(n) + ".state"));
      EXPECT_TRUE(fs::exists(files.back())) << r.err;
    }
    return files;
  }

  // Starts `stochspec args` in the background and kills it with SIGKILL as soon as `file` (its checkpoint) appears,
  // within two minutes; false if the file never appeared.
  bool killOnceWritten(const std::string& args, const fs::path& file) const {
    const fs::path pid = dir_ / "pid";
    const std::string background = "sh -c " + quoted("exec " + quoted(STOCHSPEC_BINARY) + " " + args +
                                                     " >/dev/null 2>&1 & echo $! > " + quoted(pid));
    if (std::system(background.c_str()) != 0) return false;
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::minutes(2);
    while (!fs::exists(file) && std::chrono::steady_clock::now() < deadline)
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    const pid_t child = pid_t(std::stol(readAll(pid)));
    ::kill(child, SIGKILL);
    while (::kill(child, 0) == 0) std::this_thread::sleep_for(std::chrono::milliseconds(10));  // reaped by init
    return fs::exists(file);
  }

  // The files as arguments of a command line.
  static std::string joined(const std::vector<fs::path>& files) {
    std::string s;
    for (const auto& f : files) s += " " + quoted(f);
    return s;
  }

 private:
  std::string stem_;
};

}  // namespace stochspec
