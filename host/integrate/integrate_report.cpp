#include "integrate/integrate_report.h"

#include <OpenEXR/ImfChannelList.h>
#include <OpenEXR/ImfFrameBuffer.h>
#include <OpenEXR/ImfHeader.h>
#include <OpenEXR/ImfOutputFile.h>
#include <OpenEXR/ImfStringAttribute.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <map>
#include <sstream>

#include "integrate/convergence.h"
#include "integrate/hypotheses.h"
#include "io/atomic_file.h"
#include "io/manifest.h"

namespace stochspec {
namespace {

using Config = IntegrateExperiment;

std::vector<double> references(const std::vector<Integrand>& instances) {
  std::vector<double> r;
  for (const Integrand& f : instances) r.push_back(f.reference);
  return r;
}

// Where a (strategy, test case) disagreeing with the paper is discussed: a sentence after its numbers.
using DisagreementNote = std::function<std::string(const std::string& key, IntegrandFamily testcase)>;

// convergence.csv and convergence.md: the slopes fits[s][k] of strategy s on test case k beside Figure 6's.
void writeConvergenceReport(const std::string& device, const Config& c, const std::vector<std::vector<SlopeFit>>& fits,
                            const std::filesystem::path& outDir, const DisagreementNote& note) {
  std::ostringstream conv, md;
  conv << integrationCsvHeader(device, c)
       << "# slope: weighted least squares of log rel_variance on log N; slope_se scaled by sqrt(chi2/dof) when > 1\n"
       << "strategy,testcase,slope,slope_se,n_min,n_max,paper_slope\n";
  md << "# Convergence of the variance, O(N^slope): this suite beside the paper's Figure 6\n\n"
     << "Device: " << device << ". " << c.m << " realizations × " << c.instances << " instances per test case, N ∈ {";
  for (std::size_t i = 0; i < c.ns.size(); ++i) md << (i ? ", " : "") << c.ns[i];
  md << "}, seed " << c.seed << ". Ours: slope ± standard error (weighted least squares on log–log axes). "
     << "Produced by `" << commandLine() << "`.\n\n"
     << "| strategy |";
  for (IntegrandFamily f : c.integrands) md << " " << integrandName(f) << " ours | " << integrandName(f) << " paper |";
  md << "\n|---|";
  for (std::size_t k = 0; k < c.integrands.size(); ++k) md << "---|---|";
  md << "\n";
  std::vector<std::string> notes;
  for (std::size_t s = 0; s < c.strategies.size(); ++s) {
    const std::string& key = c.strategies[s];
    md << "| " << key << " |";
    for (std::size_t k = 0; k < c.integrands.size(); ++k) {
      const SlopeFit& fit = fits[s][k];
      const double p = paperSlope(key, c.integrands[k]);
      conv << csvKey(key) << "," << integrandName(c.integrands[k]) << "," << formatG(fit.slope) << ","
           << formatG(fit.slopeSe) << "," << c.ns.front() << "," << c.ns.back() << ","
           << (std::isnan(p) ? std::string() : formatG(p)) << "\n";
      md << " " << formatG(fit.slope, 3) << " ± " << formatG(fit.slopeSe, 2) << " | "
         << (std::isnan(p) ? "–" : formatG(p, 5)) << " |";
      if (!std::isnan(p) && std::abs(fit.slope - p) > 2 * fit.slopeSe)
        notes.push_back("- **" + key + ", " + integrandName(c.integrands[k]) + "**: ours " + formatG(fit.slope, 3) +
                        " ± " + formatG(fit.slopeSe, 2) + ", paper " + formatG(p, 5) + " (" +
                        formatG(std::abs(fit.slope - p) / fit.slopeSe, 2) + " SE). " + note(key, c.integrands[k]));
    }
    md << "\n";
  }
  md << "\n## Disagreements by more than 2 standard errors\n\n";
  if (notes.empty()) md << "None.\n";
  for (const std::string& n : notes) md << n << "\n";
  writeTextFile(outDir / "convergence.csv", conv.str());
  writeTextFile(outDir / "convergence.md", md.str());
}

nlohmann::json reportConvergence(const Config& c, const EstimateSource& source, const std::string& device,
                                 const std::filesystem::path& outDir) {
  const auto integrands = integrandInstances(c);
  std::ostringstream csv;
  csv << integrationCsvHeader(device, c)
      << "strategy,testcase,n,rel_error,rel_error_se,rel_variance,rel_variance_log_se,mean_error,mean_error_se\n";
  // summaries[strategy][integrand] over ns
  std::vector<std::vector<std::vector<EstimateSummary>>> summaries(c.strategies.size());
  for (std::size_t s = 0; s < c.strategies.size(); ++s) {
    summaries[s].resize(integrands.size());
    for (int n : c.ns) {
      const EstimateSet& est = source(c.strategies[s], n);
      for (std::size_t k = 0; k < integrands.size(); ++k) {
        const EstimateSummary e = summarizeEstimates(est[k], c.m, references(integrands[k]));
        summaries[s][k].push_back(e);
        csv << csvKey(c.strategies[s]) << "," << integrandName(c.integrands[k]) << "," << n << ","
            << formatG(e.relError) << "," << formatG(e.relErrorSe) << "," << formatG(e.relVariance) << ","
            << formatG(e.relVarianceLogSe) << "," << formatG(e.meanError) << "," << formatG(e.meanErrorSe) << "\n";
      }
    }
  }
  writeTextFile(outDir / (c.name + ".csv"), csv.str());
  nlohmann::json outputs = {{"estimates_csv", c.name + ".csv"}};
  if (c.slopes) {
    std::vector<std::vector<SlopeFit>> fits(c.strategies.size());
    for (std::size_t st = 0; st < c.strategies.size(); ++st)
      for (std::size_t k = 0; k < integrands.size(); ++k)
        fits[st].push_back(fitSubset(c.ns, summaries[st][k], c.ns, true));
    writeConvergenceReport(device, c, fits, outDir, [](const std::string&, IntegrandFamily) {
      return std::string("Its causes are tested by `stochspec run experiments/fig6-hypotheses.toml` (hypotheses.md).");
    });
    outputs["convergence_csv"] = "convergence.csv";
    outputs["convergence_md"] = "convergence.md";
  }
  return outputs;
}

// The tests of Figure 6's disagreements (kind "hypotheses"): the baseline as fig6.toml, then each hypothesis for
// every (strategy, test case) whose baseline slope is more than 2 SE from the paper's. A hypothesis with fewer
// instances uses the first ones of the baseline's estimates.
nlohmann::json reportHypotheses(const Config& c, const EstimateSource& source, const std::string& device,
                                const std::filesystem::path& outDir) {
  const auto integrands = integrandInstances(c);
  auto summariesOf = [&](const std::string& key, const std::vector<int>& ns, int instances) {
    std::vector<std::vector<EstimateSummary>> out(integrands.size());
    for (int n : ns) {
      const EstimateSet& est = source(key, n);
      for (std::size_t k = 0; k < integrands.size(); ++k) {
        const std::vector<double> first(est[k].begin(), est[k].begin() + std::ptrdiff_t(instances) * c.m);
        const std::vector<Integrand> used(integrands[k].begin(), integrands[k].begin() + instances);
        out[k].push_back(summarizeEstimates(first, c.m, references(used)));
      }
    }
    return out;
  };
  auto row = [&](const std::string& strategy, std::size_t k, const std::string& name, const std::string& key,
                 const std::vector<int>& ns, int instances, bool weighted, const SlopeFit& fit) {
    HypothesisRow r{strategy,
                    integrandName(c.integrands[k]),
                    name,
                    key,
                    int(ns.size()),
                    *std::min_element(ns.begin(), ns.end()),
                    *std::max_element(ns.begin(), ns.end()),
                    instances,
                    weighted};
    r.slope = fit.slope, r.slopeSe = fit.slopeSe, r.paper = paperSlope(strategy, c.integrands[k]);
    r.z = (r.slope - r.paper) / r.slopeSe;
    return r;
  };
  std::vector<HypothesisRow> rows;
  std::vector<std::vector<SlopeFit>> fits(c.strategies.size());
  std::map<std::string, std::vector<bool>> disagrees;  // per strategy, per test case
  for (std::size_t s = 0; s < c.strategies.size(); ++s) {
    const auto sums = summariesOf(c.strategies[s], c.ns, c.instances);
    for (std::size_t k = 0; k < integrands.size(); ++k) {
      fits[s].push_back(fitSubset(c.ns, sums[k], c.ns, true));
      rows.push_back(row(c.strategies[s], k, "baseline", c.strategies[s], c.ns, c.instances, true, fits[s][k]));
      rows.back().baselineSlope = rows.back().slope;
      disagrees[c.strategies[s]].push_back(std::abs(rows.back().z) > 2);
    }
  }
  const std::vector<HypothesisRow> baselines = rows;
  for (const Hypothesis& h : c.hypotheses)
    for (const std::string& strategy : h.strategies.empty() ? c.strategies : h.strategies) {
      const std::vector<bool>& d = disagrees[strategy];
      if (std::none_of(d.begin(), d.end(), [](bool b) { return b; })) continue;
      const std::string key = hypothesisKey(h, strategy);
      const std::vector<int>& ns = h.ns.empty() ? c.ns : h.ns;
      const int instances = h.instances == 0 ? c.instances : h.instances;
      const auto sums = summariesOf(key, ns, instances);
      for (std::size_t k = 0; k < integrands.size(); ++k) {
        if (!d[k]) continue;
        rows.push_back(
            row(strategy, k, h.name, key, ns, instances, h.weighted, fitSubset(ns, sums[k], ns, h.weighted)));
        for (const HypothesisRow& b : baselines)
          if (b.strategy == strategy && b.testcase == rows.back().testcase) rows.back().baselineSlope = b.slope;
      }
    }
  std::map<std::pair<std::string, std::string>, std::string> conclusions;
  for (const HypothesisRow& b : baselines) {
    std::vector<HypothesisRow> tested;
    for (const HypothesisRow& r : rows)
      if (r.hypothesis != "baseline" && r.strategy == b.strategy && r.testcase == b.testcase) tested.push_back(r);
    conclusions[{b.strategy, b.testcase}] = hypothesisConclusion(b, tested, c.hypotheses);
  }

  std::ostringstream csv, preamble;
  csv << integrationCsvHeader(device, c)
      << "# z = (slope - paper) / slope_se; verdict: reproduces (|z| <= 2, slope moved at least "
      << "half way to the paper's), wider-error (|z| <= 2 only by a larger slope_se), no\n"
      << hypothesesCsvHeader();
  for (const HypothesisRow& r : rows) csv << hypothesesCsvRow(r);
  preamble << "# Figure 6's disagreements with the paper, tested by experiment\n\n"
           << "Produced by `" << commandLine() << "` (stochspec " << STOCHSPEC_VERSION << ", " << kGitCommit << ") on "
           << device << ". Baseline: " << c.m << " realizations × " << c.instances << " instances per test case, N ∈ {";
  for (std::size_t i = 0; i < c.ns.size(); ++i) preamble << (i ? ", " : "") << c.ns[i];
  preamble << "}, seed " << c.seed << ", weighted least squares (as experiments/fig6.toml). For each (strategy, "
           << "test case) whose baseline slope is more than 2 SE from the paper's, every hypothesis about that "
           << "strategy is refitted; z = (slope − paper) / SE. A hypothesis *reproduces* the paper's slope when "
           << "|z| ≤ 2 and it moved the slope at least half way from the baseline's to the paper's; *wider-error* "
           << "when |z| ≤ 2 only because its SE is larger. Rows: hypotheses.csv. Method: docs/hypotheses.md.\n";
  writeTextFile(outDir / "hypotheses.csv", csv.str());
  writeTextFile(outDir / "hypotheses.md", hypothesesMarkdown(preamble.str(), rows, c.hypotheses));
  writeConvergenceReport(device, c, fits, outDir, [&](const std::string& key, IntegrandFamily f) {
    return "Tested (hypotheses.md): " + conclusions[{key, integrandName(f)}];
  });
  return {{"hypotheses_csv", "hypotheses.csv"},
          {"hypotheses_md", "hypotheses.md"},
          {"convergence_csv", "convergence.csv"},
          {"convergence_md", "convergence.md"}};
}

void writeExr(const std::filesystem::path& path, int width, int height, const std::vector<float>& bias,
              const std::vector<float>& variance, const std::string& comment) {
  AtomicFile file(path);
  {
    Imf::Header header(width, height);
    header.compression() = Imf::ZIP_COMPRESSION;
    header.insert("comments", Imf::StringAttribute(comment));
    Imf::FrameBuffer frame;
    header.channels().insert("bias", Imf::Channel(Imf::FLOAT));
    header.channels().insert("variance", Imf::Channel(Imf::FLOAT));
    frame.insert("bias", Imf::Slice::Make(Imf::FLOAT, bias.data(), header.dataWindow()));
    frame.insert("variance", Imf::Slice::Make(Imf::FLOAT, variance.data(), header.dataWindow()));
    Imf::OutputFile out(file.tempPath().c_str(), header);
    out.setFrameBuffer(frame);
    out.writePixels(height);
  }
  file.commit();
}

// Figure 10: zone plate bias (mean over instances of |mean estimate − analytic|) and variance over (β, σ).
nlohmann::json reportFig10(const Config& c, const EstimateSource& source, const std::string& device,
                           const std::filesystem::path& outDir) {
  const std::vector<double> refs = references(integrandInstances(c).at(0));
  const int n = c.ns.at(0);
  auto measure = [&](const std::string& key) {
    const std::vector<double>& est = source(key, n).at(0);
    double bias = 0, biasVar = 0, variance = 0;
    for (int i = 0; i < c.instances; ++i) {
      const std::vector<double> part(est.begin() + i * c.m, est.begin() + (i + 1) * c.m);
      const EstimateSummary s = summarizeEstimates(part, c.m, {refs[std::size_t(i)]});
      bias += std::abs(s.meanError) / c.instances;
      biasVar += s.meanErrorSe * s.meanErrorSe / (c.instances * c.instances);
      variance += s.meanErrorSe * s.meanErrorSe * c.m / c.instances;
    }
    return std::array<double, 3>{bias, std::sqrt(biasVar), variance};
  };
  std::ostringstream csv;
  csv << integrationCsvHeader(device, c) << "# zone plate f = (1 + cos(2 pi k |x - c|^2))/2, k = " << c.params.zoneK
      << ", centre c random per instance in [1/4, 3/4]^2; N = " << n
      << "\n# bias = mean over instances of |mean estimate - analytic| (its noise floor is about 0.8 sqrt(variance / "
         "M));"
         " variance = mean over instances\n"
      << "strategy,beta,sigma,bias,bias_se,variance\n";
  const auto w = int(c.sigmas.size()), h = int(c.betas.size());
  std::vector<float> biasImage, varianceImage;
  for (double beta : c.betas)
    for (double sigma : c.sigmas) {
      const std::string key = fig10Key(beta, sigma);
      const auto r = measure(key);
      csv << csvKey(key) << "," << formatG(beta) << "," << formatG(sigma) << "," << formatG(r[0]) << ","
          << formatG(r[1]) << "," << formatG(r[2]) << "\n";
      biasImage.push_back(float(r[0]));
      varianceImage.push_back(float(r[2]));
    }
  const auto ref = measure(c.referenceStrategy);
  csv << c.referenceStrategy << ",,," << formatG(ref[0]) << "," << formatG(ref[1]) << "," << formatG(ref[2]) << "\n";
  writeTextFile(outDir / (c.name + ".csv"), csv.str());
  writeExr(outDir / (c.name + ".exr"), w, h, biasImage, varianceImage,
           "pixel (x, y) = (sigma index, beta index) of " + c.name + ".csv; channels bias, variance");
  return {{"csv", c.name + ".csv"}, {"exr", c.name + ".exr"}};
}

}  // namespace

std::vector<std::vector<Integrand>> integrandInstances(const IntegrateExperiment& c) {
  std::vector<std::vector<Integrand>> out;
  for (IntegrandFamily f : c.integrands) {
    out.emplace_back();
    for (int i = 0; i < c.instances; ++i) out.back().push_back(makeIntegrand(f, c.seed, std::uint32_t(i), c.params));
  }
  return out;
}

std::string formatG(double v, int digits) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.*g", digits, v);
  return buf;
}

std::string integrationCsvHeader(const std::string& device, const IntegrateExperiment& c) {
  return "# " + toolLine() + "\n# device: " + device + "\n# command: " + commandLine() +
         "\n# realizations per instance: " + std::to_string(c.m) + "  instances: " + std::to_string(c.instances) +
         "  seed: " + std::to_string(c.seed) +
         "\n# rel_error = mean over instances of (mean estimate / analytic - 1); rel_variance = mean over instances "
         "of (unbiased variance / mean^2)\n";
}

nlohmann::json writeIntegrationReports(const IntegrateExperiment& c, const EstimateSource& source,
                                       const std::string& device, const std::filesystem::path& outDir) {
  if (c.kind == "fig10") return reportFig10(c, source, device, outDir);
  if (c.kind == "hypotheses") return reportHypotheses(c, source, device, outDir);
  return reportConvergence(c, source, device, outDir);
}

}  // namespace stochspec
