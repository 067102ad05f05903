// Shared by the shard tests (spectrum, run, analyze, integrate): the CLI harness plus writing a run's shards.
#pragma once

#include <string>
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
