// The Figure 6 hypotheses experiment (kind "hypotheses", experiments/fig6-hypotheses.toml): its pieces on the
// CPU, then a small version end to end through `stochspec run` (few N, few instances, a few hypotheses).
#include <gtest/gtest.h>

#include <cmath>
#include <set>
#include <sstream>
#include <vector>

#include "cli_harness.h"
#include "common/error.h"
#include "integrate/hypotheses.h"
#include "integrate/integrate_experiment.h"

namespace stochspec {
namespace {

TEST(Hypotheses, VariantKeysReplaceOrModifyTheStrategy) {
  Hypothesis h;
  EXPECT_EQ(variantKey(h, "gjitter:0.1"), "gjitter:0.1");
  h.modifier = "unit.clamp";
  EXPECT_EQ(variantKey(h, "gjitter:0.1"), "gjitter.unit.clamp:0.1");
  EXPECT_EQ(variantKey(h, "jitter"), "jitter.unit.clamp");  // not a key: validation rejects it
  h.modifier.clear(), h.sampler = "sobol.lms";
  EXPECT_EQ(variantKey(h, "sobol.owen"), "sobol.lms");
}

TEST(Hypotheses, PaperSlopesAreFigure6) {
  EXPECT_DOUBLE_EQ(paperSlope("gjitter:0.1", IntegrandFamily::linear), -2.6781);
  EXPECT_DOUBLE_EQ(paperSlope("sobol.owen", IntegrandFamily::occlusion), -1.02);
  EXPECT_TRUE(std::isnan(paperSlope("sobol.lms", IntegrandFamily::occlusion)));
  EXPECT_TRUE(std::isnan(paperSlope("jitter", IntegrandFamily::gauss)));
}

TEST(Hypotheses, SubsetFitsUseTheirNAndWeights) {
  const std::vector<int> ns = {4, 16, 64, 256};
  std::vector<EstimateSummary> s(4);
  for (std::size_t i = 0; i < 4; ++i) {
    s[i].relVariance = std::pow(double(ns[i]), -1.5) * (i == 3 ? 2.0 : 1.0);  // the last point off the line
    s[i].relVarianceLogSe = i == 3 ? 1.0 : 0.01;
  }
  EXPECT_NEAR(fitSubset(ns, s, {4, 16, 64}, true).slope, -1.5, 1e-12);
  const double weighted = fitSubset(ns, s, ns, true).slope, plain = fitSubset(ns, s, ns, false).slope;
  EXPECT_NEAR(weighted, -1.5, 0.01);  // the outlier has little weight
  EXPECT_GT(plain, weighted + 0.05);  // unweighted, it pulls the slope up
}

TEST(Hypotheses, VerdictsSeparateAMovedSlopeFromAWiderError) {
  HypothesisRow r;
  r.paper = -2, r.baselineSlope = -1.5;
  r.slope = -1.9, r.slopeSe = 0.1, r.z = -1;
  EXPECT_EQ(verdict(r), "reproduces");
  r.slope = -1.6, r.slopeSe = 0.3, r.z = (r.slope - r.paper) / r.slopeSe;
  EXPECT_EQ(verdict(r), "wider-error");
  r.slopeSe = 0.1, r.z = 4;
  EXPECT_EQ(verdict(r), "no");
  r.z = NAN;
  EXPECT_EQ(verdict(r), "no");
}

TEST(Hypotheses, ConclusionsCiteTheirRows) {
  HypothesisRow b{"gjitter:0.1", "I", "baseline", "gjitter:0.1"};
  b.slope = b.baselineSlope = -1.5, b.paper = -2.2, b.slopeSe = 0.02, b.z = 35;
  HypothesisRow yes = b, no = b;
  yes.hypothesis = "sigma-per-n", yes.slope = -2.15, yes.slopeSe = 0.05, yes.z = 1;
  no.hypothesis = "clamp", no.slope = -1.52, no.z = 34;
  const std::vector<Hypothesis> hs = {{"sigma-per-n", "σ is a fraction of 1/N"}, {"clamp", "clamped"}};
  const std::string c = hypothesisConclusion(b, {no, yes}, hs);
  EXPECT_NE(c.find("reproduced within 2 SE if σ is a fraction of 1/N"), std::string::npos) << c;
  EXPECT_NE(c.find("gjitter:0.1/I/`sigma-per-n`"), std::string::npos) << c;
  EXPECT_NE(c.find("not within 2 SE: `clamp`"), std::string::npos) << c;
  EXPECT_NE(hypothesisConclusion(b, {no}, hs).find("none of the tested causes"), std::string::npos);
}

class HypothesesFile : public CliTest {};

TEST_F(HypothesesFile, TheCommittedExperimentLoadsAndBadHypothesesNameTheirLine) {
  const IntegrateExperiment c =
      loadIntegrateExperiment(fs::path(STOCHSPEC_SOURCE_DIR) / "experiments/fig6-hypotheses.toml");
  EXPECT_EQ(c.kind, "hypotheses");
  EXPECT_TRUE(c.slopes);
  EXPECT_GE(c.hypotheses.size(), 15u);
  const std::string head =
      "kind = \"hypotheses\"\nstrategies = [\"jitter\", \"gjitter:0.1\"]\nintegrands = [\"I\"]\n"
      "n = [4, 16, 64]\ninstances = 2\n";
  for (const auto& [body, message] : std::vector<std::pair<std::string, std::string>>{
           {"[[hypothesis]]\nname = \"a\"\nstrategies = [\"random\"]\n", "'random' is not one of the strategies"},
           {"[[hypothesis]]\nname = \"a\"\nmodifier = \"n\"\n", "unknown sampler 'jitter.n'"},
           {"[[hypothesis]]\nname = \"a\"\ninstances = 3\n", "at most the baseline's 2 instances"},
           {"[[hypothesis]]\nname = \"a\"\nn = [4, 16]\n", "at least three N"},
           {"[[hypothesis]]\nname = \"a\"\nsampler = \"jitter\"\nmodifier = \"n\"\n", "not both"},
           {"[[hypothesis]]\nname = \"a\"\nweight = false\n", "weight"},
       }) {
    const fs::path file = write("h.toml", head + body);
    try {
      loadIntegrateExperiment(file);
      ADD_FAILURE() << "accepted:\n" << body;
    } catch (const Error& e) {
      EXPECT_EQ(e.code(), Exit::usage);
      EXPECT_NE(std::string(e.what()).find(file.string() + ":"), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find(message), std::string::npos) << e.what();
    }
  }
  const fs::path notFig6 = write("n.toml",
                                 "kind = \"hypotheses\"\nstrategies = [\"sobol.lms\"]\nintegrands = "
                                 "[\"I\"]\nn = [4, 16, 64]\n");
  EXPECT_THROW(loadIntegrateExperiment(notFig6), Error);
}

// The experiment in small: every column, a finite z on every row, hypothesis rows for the disagreements, and the
// md files naming the command.
TEST_F(HypothesesFile, ASmallRunWritesEveryColumnAndAFiniteZOnEveryRow) {
  const fs::path file = write("small.toml", R"(name = "small"
kind = "hypotheses"
strategies = ["jitter", "sobol.owen", "gjitter:0.25", "bjitter:0.1", "poisson"]
integrands = ["II", "III"]
n = [4, 16, 64, 256]
realizations = 8
instances = 2
seed = 3
hypothesis = [
  {name = "paper-n", about = "the paper's N", n = [4, 16, 64]},
  {name = "fewer-instances", instances = 1, weighted = false},
  {name = "sigma-per-n", strategies = ["gjitter:0.25"], modifier = "n"},
  {name = "clamp", strategies = ["gjitter:0.25"], modifier = "radial.clamp"},
  {name = "sobol-lms", strategies = ["sobol.owen"], sampler = "sobol.lms"},
  {name = "sobol-unscrambled", strategies = ["sobol.owen"], sampler = "sobol"},
  {name = "sigma-disc", strategies = ["bjitter:0.1"], modifier = "radial"},
  {name = "poisson-maximal", strategies = ["poisson"], sampler = "poisson.maximal"},
]
)");
  const Outcome r = run("run " + quoted(file.string()) + outArg());
  ASSERT_EQ(r.code, 0) << r.err;
  std::istringstream csv(readAll(out_ / "hypotheses.csv"));
  std::string line, header;
  while (std::getline(csv, line) && line.rfind('#', 0) == 0) {
  }
  header = line;
  EXPECT_EQ(header.rfind("strategy,testcase,hypothesis,sampler,", 0), 0u) << header;
  for (const char* column : {"slope", "slope_se", "paper", "z", "verdict"})
    EXPECT_NE(("," + header + ",").find(std::string(",") + column + ","), std::string::npos) << column;
  const auto columns = std::count(header.begin(), header.end(), ',') + 1;
  const auto zColumn = [&] {
    std::istringstream h(header);
    int i = 0;
    for (std::string c; std::getline(h, c, ','); ++i)
      if (c == "z") return i;
    return -1;
  }();
  int rows = 0, hypothesisRows = 0;
  std::set<std::string> tested;
  while (std::getline(csv, line)) {
    ++rows;
    EXPECT_EQ(std::count(line.begin(), line.end(), ',') + 1, columns) << line;
    std::istringstream cells(line);
    std::vector<std::string> cell;
    for (std::string c; std::getline(cells, c, ',');) cell.push_back(c);
    ASSERT_GT(int(cell.size()), zColumn);
    EXPECT_TRUE(std::isfinite(std::stod(cell[std::size_t(zColumn)]))) << line;
    hypothesisRows += cell[2] != "baseline";
    tested.insert(cell[2]);
  }
  // The variants of the box's σ and of the Poisson disk run too: in this run bjitter:0.1/III and poisson/II
  // disagree (test case I's occlusion has zero variance for bjitter:0.1 at N = 4 over so few realizations).
  EXPECT_TRUE(tested.count("sigma-disc") && tested.count("poisson-maximal"));
  EXPECT_EQ(rows - hypothesisRows, 10);  // the baseline: 5 strategies × 2 test cases
  EXPECT_GT(hypothesisRows, 0);
  const std::string md = readAll(out_ / "hypotheses.md");
  EXPECT_NE(md.find("Produced by `"), std::string::npos);
  EXPECT_NE(md.find("Conclusion: "), std::string::npos) << md;
  EXPECT_NE(readAll(out_ / "convergence.md").find("Tested (hypotheses.md): "), std::string::npos);
}

}  // namespace
}  // namespace stochspec
