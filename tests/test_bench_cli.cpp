// `stochspec bench --quick` end to end: the Google Benchmark JSON with the fields the bench documents, its
// markdown table and Pareto plot, and the relations between the numbers that hold on any device, however fast.
#include <cmath>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <string>

#include "cli_harness.h"

namespace stochspec {
namespace {

class BenchCli : public CliTest {
 protected:
  BenchCli() : CliTest("stochspec-bench-") {}
};

TEST_F(BenchCli, QuickBenchReportsEveryModeWithConsistentCountsAndErrors) {
  const Outcome r = run("bench --quick --repetitions 1" + outArg());
  ASSERT_EQ(r.code, 0) << r.err;
  for (const char* name : {"bench.json", "bench.md", "pareto.png"})
    EXPECT_TRUE(fs::is_regular_file(out_ / name)) << name;
  const auto bench = nlohmann::json::parse(readAll(out_ / "bench.json"));
  const auto& context = bench.at("context");
  const double peak = context.at("peak_gflops").get<double>();
  EXPECT_GT(peak, 0);
  const std::string device = context.at("device").at("name").get<std::string>();

  std::map<std::string, double> w1Error;  // mode → max error of ⟨S⟩ at W1
  std::set<std::string> modes;
  for (const auto& row : bench.at("benchmarks")) {
    if (row.at("status") != "ok") continue;  // a mode the device cannot run (no fp64) says why instead
    const std::string mode = row.at("mode").get<std::string>();
    SCOPED_TRACE(row.at("name").get<std::string>());
    modes.insert(mode);
    EXPECT_EQ(row.at("device").get<std::string>(), device);
    const double ms = row.at("time_per_realization_ms").get<double>();
    const double n = row.at("n").get<double>(), k = row.at("k").get<double>();
    ASSERT_GT(ms, 0);
    EXPECT_GT(row.at("realizations").get<int>(), 0);
    // Nominal: 8 N flops per frequency of the half plane; executed: the outer product's 8 N (K/2 + 1)².
    EXPECT_NEAR(row.at("gflops").get<double>(), 8 * n * (k * k / 2) / (ms * 1e6),
                1e-9 * row.at("gflops").get<double>());
    EXPECT_NEAR(row.at("executed_gflops").get<double>(), 8 * n * (k / 2 + 1) * (k / 2 + 1) / (ms * 1e6),
                1e-9 * row.at("executed_gflops").get<double>());
    EXPECT_NEAR(row.at("peak_fraction").get<double>(), row.at("gflops").get<double>() / peak, 1e-12);
    const double maxError = row.at("max_error").get<double>(), rms = row.at("rms_error").get<double>();
    EXPECT_GE(maxError, rms);
    EXPECT_GE(rms, 0);
    for (const char* stat : {"periodogram", "variance"}) {
      const std::string s = stat;
      EXPECT_GE(row.at(s + "_max_rel_error").get<double>(), row.at(s + "_rms_rel_error").get<double>()) << s;
      EXPECT_LE(row.at(s + "_max_rel_error").get<double>(), 1e-3) << s << ": rounding, not a wrong statistic";
      EXPECT_EQ(row.at(s + "_worst_frequency").get<std::string>().substr(0, 1), "(") << s;
    }
    if (mode != "naive32") {
      EXPECT_LE(maxError, 1e-6) << "an exact-phase mode is within 1e-6 of the fp64 reference";
    }
    if (mode == "fp64") {
      EXPECT_LE(maxError, 1e-12);
    }
    if (row.at("workload") == "W1") w1Error[mode] = maxError;
  }
  EXPECT_TRUE(modes.count("naive32") && modes.count("exact32")) << "modes that need no fp64 always run";
  EXPECT_GT(w1Error["naive32"], 10 * w1Error["exact32"]) << "the naive phase must show what accuracy costs";

  // The hard cases: the accurate modes pass all, the naive one fails some (the bench lists by how much).
  int naiveFailures = 0;
  for (const auto& h : bench.at("hard_cases")) {
    const std::string mode = h.at("mode").get<std::string>();
    const bool passed = h.at("passed").get<bool>();
    EXPECT_EQ(passed, h.at("max_error").get<double>() <= h.at("tolerance").get<double>());
    if (mode == "exact32-acc64" || mode == "fp64") {
      EXPECT_TRUE(passed) << mode << ": " << h.at("case");
    }
    naiveFailures += mode == "naive32" && !passed;
  }
  EXPECT_GT(naiveFailures, 0);

  const std::string table = readAll(out_ / "bench.md");
  EXPECT_NE(table.find("| W1 | exact32 |"), std::string::npos) << table;
  EXPECT_NE(table.find("executed % of peak"), std::string::npos);
}

// --upsampling names the NUFFT rows' σ (validated before any work): each row says which ran, its fine grid and
// hard cases follow.
TEST_F(BenchCli, NufftRowsAtTheAskedUpsampling) {
  expectFailure("bench --method direct --upsampling 2" + outArg(), 2, "--upsampling sets the NUFFT rows");
  expectFailure("bench --quick --method nufft --tolerance 1e-2 --upsampling 3" + outArg(), 2, "unknown upsampling");
  const Outcome r = run("bench --quick --repetitions 1 --method nufft --tolerance 1e-2 --upsampling 1.25" + outArg());
  ASSERT_EQ(r.code, 0) << r.err;
  const auto bench = nlohmann::json::parse(readAll(out_ / "bench.json"));
  for (const auto& row : bench.at("benchmarks")) {
    ASSERT_EQ(row.at("status"), "ok") << row.dump();
    EXPECT_EQ(row.at("mode"), "nufft32-1e-02-s1.25");
    EXPECT_EQ(row.at("nufft_upsampling"), "1.25");
    EXPECT_EQ(row.at("nufft_fine_grid").get<int>(), 640) << "K = 512";
    EXPECT_LE(row.at("max_error").get<double>(), 10 * 1e-2);
  }
  for (const auto& h : bench.at("hard_cases")) EXPECT_TRUE(h.at("passed").get<bool>()) << h.dump();
  EXPECT_NE(readAll(out_ / "bench.md").find("| W1 | nufft32-1e-02-s1.25 |"), std::string::npos);
}

// --method nufft benches only NUFFT rows at the --tolerance asked, lists each row's hard cases against 10ε, and
// fits a cost model that --cost-model hands to --method auto.
TEST_F(BenchCli, NufftRowsAtTheAskedToleranceAndTheirFittedCostModel) {
  const Outcome r = run("bench --quick --repetitions 1 --method nufft --tolerance 1e-2" + outArg());
  ASSERT_EQ(r.code, 0) << r.err;
  const auto bench = nlohmann::json::parse(readAll(out_ / "bench.json"));
  std::set<std::string> modes;
  for (const auto& row : bench.at("benchmarks")) {
    ASSERT_EQ(row.at("status"), "ok") << row.dump();
    EXPECT_EQ(row.at("method"), "nufft");
    EXPECT_EQ(row.at("tolerance").get<double>(), 1e-2);
    EXPECT_LE(row.at("max_error").get<double>(), 10 * 1e-2);
    modes.insert(row.at("mode").get<std::string>());
  }
  EXPECT_EQ(modes, std::set<std::string>{"nufft32-1e-02"});
  int hard = 0;
  for (const auto& h : bench.at("hard_cases")) {
    EXPECT_EQ(h.at("mode"), "nufft32-1e-02");
    EXPECT_EQ(h.at("tolerance").get<double>(), 10 * 1e-2);
    EXPECT_TRUE(h.at("passed").get<bool>()) << h.dump();
    ++hard;
  }
  EXPECT_EQ(hard, 4);
  const auto& model = bench.at("cost_model");
  EXPECT_NE(model.at("source").get<std::string>().find("fitted: nufft32"), std::string::npos) << model.dump();
  EXPECT_GT(model.at("nufft32").at("spread_ns").get<double>(), 0);
  EXPECT_NE(readAll(out_ / "bench.md").find("--cost-model"), std::string::npos);

  const Outcome a = run("spectrum -s random -n 64 -m 2 -r 16 --method auto --cost-model " +
                        quoted(out_ / "bench.json") + outArg("auto"));
  ASSERT_EQ(a.code, 0) << a.err;
  const auto manifest = nlohmann::json::parse(readAll(out_ / "auto" / "random.json"));
  EXPECT_NE(manifest.dump().find((out_ / "bench.json").string()), std::string::npos)
      << "the manifest names the cost model auto used";
}

TEST_F(BenchCli, FlagsThatBenchNothingAreRefused) {
  expectFailure("bench --method direct --tolerance 1e-3" + outArg(), 2, "--tolerance");
  expectFailure("bench --quick --method nufft" + outArg(), 2, "--tolerance");
  expectFailure("bench --tolerance 1e-13" + outArg(), 2);
  expectFailure("bench --method fast" + outArg(), 2);
  const fs::path broken = write("broken.json", "{\"cost_model\": {}}");
  expectFailure("spectrum -s random -n 16 -m 2 -r 16 --method auto --cost-model " + quoted(broken) + outArg(), 3,
                "direct_ns_per_term");
}

}  // namespace
}  // namespace stochspec
