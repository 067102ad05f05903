#include "integrate/hypotheses.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <map>
#include <sstream>

namespace stochspec {
namespace {

// Figure 6 of the paper: exponents of the variance's convergence O(N^slope), test cases I, II, III.
const std::map<std::string, std::array<double, 3>> kPaperSlopes = {
    {"random", {-1.0020, -0.9745, -1.0098}},      {"poisson", {-1.0605, -1.1902, -1.3629}},
    {"jitter", {-1.4171, -1.1877, -1.5003}},      {"sobol.owen", {-1.0200, -1.0374, -1.0879}},
    {"halton", {-1.4233, -1.2927, -1.5890}},      {"lhs", {-1.0112, -1.1255, -1.0903}},
    {"hammersley", {-1.3813, -1.2324, -1.7772}},  {"bjitter:0.1", {-1.8969, -1.6161, -1.7370}},
    {"gjitter:0.1", {-2.2478, -2.1373, -2.6781}}, {"gjitter:0.25", {-2.1368, -1.9015, -2.5759}},
    {"gjitter:0.5", {-1.9464, -1.7070, -2.3969}}, {"gjitter:1", {-1.7542, -1.5311, -2.0955}}};

std::string g(double v, int digits) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.*g", digits, v);
  return buf;
}

const Hypothesis* findHypothesis(const std::vector<Hypothesis>& hs, const std::string& name) {
  for (const Hypothesis& h : hs)
    if (h.name == name) return &h;
  return nullptr;
}

std::string join(const std::vector<std::string>& parts, const std::string& last) {
  std::string out;
  for (std::size_t i = 0; i < parts.size(); ++i) out += (i == 0 ? "" : i + 1 == parts.size() ? last : ", ") + parts[i];
  return out;
}

}  // namespace

std::string csvKey(std::string key) {
  std::replace(key.begin(), key.end(), ',', ';');
  return key;
}

double paperSlope(const std::string& strategy, IntegrandFamily testcase) {
  const auto found = kPaperSlopes.find(strategy);
  const int index = int(testcase);  // occlusion, constant, linear = I, II, III
  return found == kPaperSlopes.end() || index > 2 ? NAN : found->second[std::size_t(index)];
}

std::string variantKey(const Hypothesis& h, const std::string& strategy) {
  if (!h.sampler.empty()) return h.sampler;
  if (h.modifier.empty()) return strategy;
  const std::size_t colon = std::min(strategy.find(':'), strategy.size());
  return strategy.substr(0, colon) + "." + h.modifier + strategy.substr(colon);
}

SlopeFit fitSubset(const std::vector<int>& allNs, const std::vector<EstimateSummary>& summaries,
                   const std::vector<int>& ns, bool weighted) {
  std::vector<double> x, y, se;
  for (int n : ns) {
    const auto i = std::size_t(std::find(allNs.begin(), allNs.end(), n) - allNs.begin());
    x.push_back(n), y.push_back(summaries.at(i).relVariance), se.push_back(summaries.at(i).relVarianceLogSe);
  }
  return fitLogLog(x, y, weighted ? se : std::vector<double>{});
}

std::string verdict(const HypothesisRow& r) {
  if (r.hypothesis == "baseline") return std::abs(r.z) <= 2 ? "agrees" : "disagrees";
  if (!(std::abs(r.z) <= 2)) return "no";
  return std::abs(r.slope - r.paper) <= std::abs(r.baselineSlope - r.paper) / 2 ? "reproduces" : "wider-error";
}

std::string hypothesesCsvHeader() {
  return "strategy,testcase,hypothesis,sampler,n_count,n_min,n_max,instances,weighted,slope,slope_se,paper,z,"
         "baseline_slope,verdict\n";
}

std::string hypothesesCsvRow(const HypothesisRow& r) {
  std::ostringstream s;
  s << csvKey(r.strategy) << "," << r.testcase << "," << r.hypothesis << "," << csvKey(r.sampler) << "," << r.nCount
    << "," << r.nMin << "," << r.nMax << "," << r.instances << "," << (r.weighted ? "true" : "false") << ","
    << g(r.slope, 17) << "," << g(r.slopeSe, 17) << "," << g(r.paper, 17) << "," << g(r.z, 17) << ","
    << g(r.baselineSlope, 17) << "," << verdict(r) << "\n";
  return s.str();
}

std::string hypothesisConclusion(const HypothesisRow& baseline, const std::vector<HypothesisRow>& tested,
                                 const std::vector<Hypothesis>& hypotheses) {
  std::vector<HypothesisRow> sorted = tested;
  std::sort(sorted.begin(), sorted.end(),
            [](const HypothesisRow& a, const HypothesisRow& b) { return std::abs(a.z) < std::abs(b.z); });
  std::vector<std::string> reproduce, wider, no;
  for (const HypothesisRow& r : sorted) {
    const std::string v = verdict(r), cite = "`" + r.hypothesis + "` (z = " + g(r.z, 2) + ")";
    (v == "reproduces" ? reproduce : v == "wider-error" ? wider : no).push_back(cite);
  }
  std::string s;
  if (!reproduce.empty()) {
    const Hypothesis* best = findHypothesis(hypotheses, sorted.front().hypothesis);
    s = "the paper's slope is reproduced within 2 SE if " + (best ? best->about : sorted.front().hypothesis) +
        " — hypotheses.csv rows " + baseline.strategy + "/" + baseline.testcase + "/" + join(reproduce, " and ");
  } else if (tested.empty()) {
    s = "no hypothesis in the experiment is about this strategy";
  } else {
    s = "none of the tested causes reproduces the paper's slope (hypotheses.csv rows " + baseline.strategy + "/" +
        baseline.testcase + "/…)";
  }
  if (!wider.empty())
    s += "; " + join(wider, " and ") + (wider.size() == 1 ? " reaches" : " reach") + " 2 SE only by a wider error";
  if (!no.empty()) s += "; not within 2 SE: " + join(no, " and ");
  return s + ".";
}

std::string hypothesesMarkdown(const std::string& preamble, const std::vector<HypothesisRow>& rows,
                               const std::vector<Hypothesis>& hypotheses) {
  std::ostringstream md;
  md << preamble << "\n## Hypotheses\n\n";
  for (const Hypothesis& h : hypotheses) md << "- `" << h.name << "`: " << h.about << "\n";
  md << "\n## Disagreements by more than 2 standard errors\n\n";
  int disagreements = 0;
  for (const HypothesisRow& b : rows) {
    if (b.hypothesis != "baseline" || std::abs(b.z) <= 2) continue;
    ++disagreements;
    std::vector<HypothesisRow> tested;
    for (const HypothesisRow& r : rows)
      if (r.hypothesis != "baseline" && r.strategy == b.strategy && r.testcase == b.testcase) tested.push_back(r);
    md << "### " << b.strategy << ", " << b.testcase << ": ours " << g(b.slope, 3) << " ± " << g(b.slopeSe, 2)
       << ", paper " << g(b.paper, 5) << " (z = " << g(b.z, 3) << ")\n\n"
       << "| hypothesis | sampler | N (count, range) | instances | fit | slope ± SE | z | verdict |\n"
       << "|---|---|---|---|---|---|---|---|\n";
    for (const HypothesisRow& r : tested)
      md << "| " << r.hypothesis << " | " << r.sampler << " | " << r.nCount << ", " << r.nMin << "–" << r.nMax << " | "
         << r.instances << " | " << (r.weighted ? "weighted" : "unweighted") << " | " << g(r.slope, 3) << " ± "
         << g(r.slopeSe, 2) << " | " << g(r.z, 3) << " | " << verdict(r) << " |\n";
    md << "\nConclusion: " << hypothesisConclusion(b, tested, hypotheses) << "\n\n";
  }
  if (disagreements == 0) md << "None.\n";
  return md.str();
}

}  // namespace stochspec
