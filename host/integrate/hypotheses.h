// Tests of the reasons for disagreeing with the paper's Figure 6 (experiments/fig6-hypotheses.toml,
// docs/hypotheses.md). A hypothesis is a variant of a strategy (another sampler key) or of the fit (other N, fewer
// instances, unweighted least squares); the experiment refits the slope under it for every (strategy, test
// case) whose baseline slope disagrees with the paper's by more than 2 standard errors.
#pragma once

#include <string>
#include <vector>

#include "integrate/convergence.h"
#include "integrate/integrands.h"

namespace stochspec {

struct Hypothesis {
  std::string name;                     // a plain word, the `hypothesis` column
  std::string about;                    // what it supposes, in words (used in the conclusions)
  std::vector<std::string> strategies;  // the Figure 6 strategies it is about; empty: all of them
  std::string sampler;                  // the key it uses instead of the strategy's, or
  std::string modifier;                 // a modifier inserted after the family name: gjitter:0.1 → gjitter.n:0.1
  std::vector<int> ns;                  // empty: the baseline's N
  int instances = 0;                    // 0: the baseline's; fewer use the first instances of the baseline's
  bool weighted = true;                 // false: ordinary least squares
};

// The slope of the paper's Figure 6 for a strategy key and test case I, II or III; NaN for any other.
double paperSlope(const std::string& strategy, IntegrandFamily testcase);

// The sampler key hypothesis `h` uses for Figure 6 strategy `strategy`.
std::string variantKey(const Hypothesis& h, const std::string& strategy);

// The least-squares slope of relative variance against N over `ns` ⊆ the summaries' N (same order as `allNs`).
SlopeFit fitSubset(const std::vector<int>& allNs, const std::vector<EstimateSummary>& summaries,
                   const std::vector<int>& ns, bool weighted);

// One fitted slope: a row of hypotheses.csv. The baseline's rows have hypothesis "baseline".
struct HypothesisRow {
  std::string strategy, testcase, hypothesis, sampler;
  int nCount = 0, nMin = 0, nMax = 0, instances = 0;
  bool weighted = true;
  double slope = 0, slopeSe = 0, paper = 0, z = 0;  // z = (slope − paper) / slope_se
  double baselineSlope = 0;
};

// How a hypothesis's row relates to the paper: within 2 SE with the slope moved at least half way from the
// baseline's to the paper's ("reproduces"), within 2 SE only because its error is wider ("wider-error"), or not
// within 2 SE ("no"). A baseline row "agrees" or "disagrees".
std::string verdict(const HypothesisRow& row);

// A sampler key in a CSV cell: parameter lists (ugjitter:1,0.25) are written with ';'.
std::string csvKey(std::string key);

std::string hypothesesCsvHeader();
std::string hypothesesCsvRow(const HypothesisRow& row);

// The one-sentence conclusion for a disagreement: `baseline` and the hypotheses' rows for it, citing them.
std::string hypothesisConclusion(const HypothesisRow& baseline, const std::vector<HypothesisRow>& tested,
                                 const std::vector<Hypothesis>& hypotheses);

// hypotheses.md after `preamble`: per disagreement a table of its rows and the conclusion.
std::string hypothesesMarkdown(const std::string& preamble, const std::vector<HypothesisRow>& rows,
                               const std::vector<Hypothesis>& hypotheses);

}  // namespace stochspec
