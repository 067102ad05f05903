// --method auto's cost model (spectrum/cost_model.h): the crossover it states, and the file bench writes and
// --cost-model reads, refused whole when any constant is missing or unusable.
#include <gtest/gtest.h>

#include <cmath>

#include "bench/bench.h"
#include "common/error.h"
#include "spectrum/cost_model.h"
#include "spectrum/nufft.h"
#include "temp_dir.h"

namespace stochspec {
namespace {

TEST(CostModel, CrossoverIsWhereTheNufftBecomesCheaper) {
  const CostModel& m = builtinCostModel();
  for (const char* mode : {"exact32", "fp64"})
    for (int k : {64, 512, 2048})
      for (double eps : {1e-2, 1e-4, 1e-6, 1e-12})
        for (const Upsampling sigma : {Upsampling::two, Upsampling::fiveFourths}) {
          const bool fp64 = mode == std::string("fp64");
          if (!upsamplingReaches(sigma, eps, fp64)) continue;
          const int w = nufftWidth(eps, sigma), nf = nufftFineGrid(k, w, sigma);
          const long long n = crossoverN(m, mode, fp64, k, nf, w);
          if (n == 0) {  // never: the direct sum's per-point cost is the smaller
            EXPECT_LE(directCostMs(m, mode, 1 << 20, k), nufftCostMs(m, fp64, 1 << 20, nf, w));
            continue;
          }
          EXPECT_LT(nufftCostMs(m, fp64, int(n), nf, w), directCostMs(m, mode, int(n), k)) << mode << k << eps;
          EXPECT_GE(nufftCostMs(m, fp64, int(n - 1), nf, w), directCostMs(m, mode, int(n - 1), k)) << mode << k << eps;
          EXPECT_EQ(chooseMethod(Method::automatic, int(n), k, eps, mode, m, sigma).method, Method::nufft);
          EXPECT_EQ(chooseMethod(Method::automatic, int(n - 1), k, eps, mode, m, sigma).method, Method::direct);
        }
}

// auto σ: the cheaper of the two by the model, at every N, the choice and both estimates in `why`; a σ asked for
// is kept (and refused where it does not reach ε).
TEST(CostModel, UpsamplingIsTheCheaperByTheModel) {
  const CostModel& m = builtinCostModel();
  for (int k : {64, 512})
    for (int n : {1, 1024, 4096, 65536, 1 << 20}) {
      const int w2 = nufftWidth(1e-4, Upsampling::two), w125 = nufftWidth(1e-4, Upsampling::fiveFourths);
      const double two = nufftCostMs(m, false, n, nufftFineGrid(k, w2, Upsampling::two), w2),
                   fiveFourths = nufftCostMs(m, false, n, nufftFineGrid(k, w125, Upsampling::fiveFourths), w125);
      const UpsamplingChoice c = chooseUpsampling(Upsampling::automatic, 1e-4, k, n, false, m);
      EXPECT_EQ(c.upsampling, fiveFourths < two ? Upsampling::fiveFourths : Upsampling::two) << k << " " << n;
      EXPECT_NE(c.why.find("sigma = 2 (nf = " + std::to_string(2 * k)), std::string::npos) << c.why;
      EXPECT_NE(c.why.find("sigma = 1.25 (nf = "), std::string::npos) << c.why;
    }
  // The built-in model: at K = 512, σ = 1.25 at W2 and W3 (the FFT dominates), σ = 2 at N = 10⁶ (the spreading).
  EXPECT_EQ(chooseUpsampling(Upsampling::automatic, 1e-4, 512, 1024, false, m).upsampling, Upsampling::fiveFourths);
  EXPECT_EQ(chooseUpsampling(Upsampling::automatic, 1e-4, 512, 4096, false, m).upsampling, Upsampling::fiveFourths);
  EXPECT_EQ(chooseUpsampling(Upsampling::automatic, 1e-4, 512, 1000000, false, m).upsampling, Upsampling::two);
  // ε = 1e-6 in fp32: σ = 1.25 does not reach it, so auto keeps 2 and says why.
  const UpsamplingChoice fp32 = chooseUpsampling(Upsampling::automatic, 1e-6, 512, 1024, false, m);
  EXPECT_EQ(fp32.upsampling, Upsampling::two);
  EXPECT_NE(fp32.why.find("sigma = 1.25 does not reach eps"), std::string::npos) << fp32.why;
  EXPECT_EQ(chooseUpsampling(Upsampling::two, 1e-4, 512, 1024, false, m).upsampling, Upsampling::two);
  EXPECT_THROW(chooseUpsampling(Upsampling::fiveFourths, 1e-6, 512, 1024, false, m), Error);
  // --method nufft's why names σ too.
  EXPECT_NE(chooseMethod(Method::nufft, 1024, 512, 1e-4, "exact32", m).why.find("sigma = 1.25"), std::string::npos);
}

// Rows as runBench writes them, at both σ, timed by a known model: the fit must give it back (its constants are per
// nf² and N·w², so rows of either fine grid measure the same ones).
TEST(CostModel, BenchFitRecoversTheConstantsThatTimedItsRows) {
  CostModel truth = builtinCostModel();
  truth.directNs["exact32"] = 3.5;
  truth.nufft32 = {11, 55, 90};
  truth.nufft64 = {25, 80, 300};
  nlohmann::json rows = nlohmann::json::array();
  const int k = 64, m = 4;
  rows.push_back({{"status", "unsupported"}, {"name", "spectrum/fp64/W1"}});
  for (int n : {256, 4096}) {
    rows.push_back({{"status", "ok"},
                    {"method", "direct"},
                    {"mode", "exact32"},
                    {"n", n},
                    {"k", k},
                    {"realizations", m},
                    {"time_per_realization_ms", directCostMs(truth, "exact32", n, k)}});
    const struct {
      const char* mode;
      double eps;
      Upsampling sigma;
      bool fp64;
    } nufftRows[] = {{"nufft32-1e-06", 1e-6, Upsampling::two, false},
                     {"nufft32-1e-04-s1.25", 1e-4, Upsampling::fiveFourths, false},
                     {"nufft64-1e-12", 1e-12, Upsampling::two, true},
                     {"nufft64-1e-06-s1.25", 1e-6, Upsampling::fiveFourths, true}};
    for (const auto& [mode, eps, sigma, fp64] : nufftRows) {
      const NufftCost& c = fp64 ? truth.nufft64 : truth.nufft32;
      const int w = nufftWidth(eps, sigma), nf = nufftFineGrid(k, w, sigma);
      const double nf2 = double(nf) * nf;
      rows.push_back({{"status", "ok"},
                      {"method", "nufft"},
                      {"mode", mode},
                      {"n", n},
                      {"k", k},
                      {"realizations", m},
                      {"nufft_width", w},
                      {"nufft_fine_grid", nf},
                      {"time_per_realization_ms", 1.0},
                      {"stage_ms",
                       {{"spread", c.spreadNs * n * w * w * m * 1e-6},
                        {"convert", 0.5 * c.gridNs * nf2 * m * 1e-6},
                        {"deconvolve", 0.5 * c.gridNs * nf2 * m * 1e-6},
                        {"fft", c.fftNs * nf2 * std::log2(nf2) * m * 1e-6},
                        {"accumulate", 7.0}}}});
    }
  }
  const CostModel fit = fitCostModel(rows, "test device");
  EXPECT_NEAR(fit.directNs.at("exact32"), 3.5, 1e-12);
  EXPECT_EQ(fit.directNs.at("fp64"), builtinCostModel().directNs.at("fp64")) << "no fp64 row: built in";
  for (const auto& [got, want] : {std::pair{fit.nufft32, truth.nufft32}, std::pair{fit.nufft64, truth.nufft64}}) {
    EXPECT_NEAR(got.fftNs, want.fftNs, 1e-9 * want.fftNs);
    EXPECT_NEAR(got.gridNs, want.gridNs, 1e-9 * want.gridNs);
    EXPECT_NEAR(got.spreadNs, want.spreadNs, 1e-9 * want.spreadNs);
  }
  EXPECT_NE(fit.source.find("test device"), std::string::npos);
  EXPECT_NE(fit.source.find("fitted: exact32, nufft32, nufft64; built in: exact32-acc64, fp64, naive32"),
            std::string::npos)
      << fit.source;
}

class CostModelFile : public TempDirTest {};

TEST_F(CostModelFile, WhatBenchWritesReadsBack) {
  CostModel m = builtinCostModel();
  m.directNs["fp64"] = 9.5;
  m.nufft64.spreadNs = 333;
  m.source = "test";
  const fs::path file = write("bench.json", nlohmann::json{{"cost_model", costModelJson(m)}}.dump());
  const CostModel back = readCostModel(file);
  EXPECT_EQ(back.directNs, m.directNs);
  EXPECT_EQ(back.nufft64.spreadNs, 333);
  EXPECT_EQ(back.nufft32.fftNs, m.nufft32.fftNs);
  EXPECT_NE(back.source.find(file.string()), std::string::npos);
  EXPECT_NE(chooseMethod(Method::automatic, 4096, 512, 1e-6, "fp64", back).why.find(file.string()), std::string::npos);
}

// exact32-acc64's NUFFT runs in fp64 where the model finds that cheaper: at ε = 1e-6 fp64 reaches σ = 1.25, whose
// grid has 0.39 times the cells, so with the built-in constants it wins at N = 1024 on 512². The other modes keep
// their own arithmetic.
TEST(NufftArithmetic, Acc64TakesTheCheaperAndTheOtherModesTheirOwn) {
  const CostModel& m = builtinCostModel();
  const ArithmeticChoice small = chooseNufftArithmetic("exact32-acc64", Upsampling::automatic, 1e-6, 512, 1024, m);
  EXPECT_TRUE(small.fp64) << small.why;
  EXPECT_NE(small.why.find("fp32 at sigma = 2"), std::string::npos) << small.why;
  EXPECT_FALSE(chooseNufftArithmetic("exact32", Upsampling::automatic, 1e-6, 512, 1024, m).fp64);
  EXPECT_TRUE(chooseNufftArithmetic("fp64", Upsampling::automatic, 1e-6, 512, 65536, m).fp64);
  // σ = 1.25 asked for at 1e-6: only fp64 reaches it, which acc64 may use and exact32 may not.
  EXPECT_TRUE(chooseNufftArithmetic("exact32-acc64", Upsampling::fiveFourths, 1e-6, 512, 65536, m).fp64);
  EXPECT_THROW(chooseNufftArithmetic("exact32", Upsampling::fiveFourths, 1e-6, 512, 1024, m), Error);
  // auto's direct-or-NUFFT estimate uses the same arithmetic: the NUFFT wins at N = 1024 on 512² in acc64.
  EXPECT_EQ(chooseMethod(Method::automatic, 1024, 512, 1e-6, "exact32-acc64", m, Upsampling::automatic).method,
            Method::nufft);
}

TEST_F(CostModelFile, AnythingIncompleteIsRefused) {
  nlohmann::json good = costModelJson(builtinCostModel());
  std::vector<std::pair<std::string, std::string>> bad = {
      {"not json", "{"},
      {"array", "[1, 2]"},
      {"missing mode",
       [&] {
         nlohmann::json j = good;
         j["direct_ns_per_term"].erase("naive32");
         return j.dump();
       }()},
      {"negative",
       [&] {
         nlohmann::json j = good;
         j["nufft32"]["spread_ns"] = -1;
         return j.dump();
       }()},
      {"zero",
       [&] {
         nlohmann::json j = good;
         j["nufft64"]["fft_ns"] = 0;
         return j.dump();
       }()},
      {"string",
       [&] {
         nlohmann::json j = good;
         j["direct_ns_per_term"]["fp64"] = "2";
         return j.dump();
       }()},
      {"no nufft64",
       [&] {
         nlohmann::json j = good;
         j.erase("nufft64");
         return j.dump();
       }()},
  };
  for (const auto& [what, text] : bad) {
    const fs::path file = write("model.json", text);
    try {
      readCostModel(file);
      ADD_FAILURE() << what << " was accepted";
    } catch (const Error& e) {
      EXPECT_EQ(e.code(), Exit::input) << what;
      EXPECT_EQ(std::string(e.what()).rfind(file.string() + ":", 0), 0u) << what << ": " << e.what();
    }
  }
  EXPECT_THROW(readCostModel(dir_ / "absent.json"), Error);
}

}  // namespace
}  // namespace stochspec
