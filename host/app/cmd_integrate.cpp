// `stochspec integrate`: secondary estimators of the integrands of host/integrate on the device, either from
// the command line (-s KEYS --integrand I -n N… [--predict]) or from an experiment file (the paper's Figures 5,
// 6 and 10: experiments/fig5.toml, fig6.toml, fig10.toml).
#include <OpenEXR/ImfChannelList.h>
#include <OpenEXR/ImfFrameBuffer.h>
#include <OpenEXR/ImfHeader.h>
#include <OpenEXR/ImfOutputFile.h>
#include <OpenEXR/ImfStringAttribute.h>
#include <toml++/toml.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <map>
#include <sstream>

#include "app/commands.h"
#include "app/options.h"
#include "app/plot_script.h"
#include "app/progress.h"
#include "common/error.h"
#include "common/limits.h"
#include "integrate/convergence.h"
#include "integrate/gpu_integrate.h"
#include "integrate/hypotheses.h"
#include "integrate/integrands.h"
#include "integrate/integrate_experiment.h"
#include "integrate/predict.h"
#include "io/atomic_file.h"
#include "io/experiment.h"
#include "io/file_kind.h"
#include "io/manifest.h"
#include "io/toml_fields.h"
#include "samplers/gpu_samplers.h"

namespace stochspec {
namespace {

using Config = IntegrateExperiment;

std::vector<Integrand> instancesOf(IntegrandFamily family, const Config& c) {
  std::vector<Integrand> out;
  for (int i = 0; i < c.instances; ++i) out.push_back(makeIntegrand(family, c.seed, std::uint32_t(i), c.params));
  return out;
}

std::vector<double> references(const std::vector<Integrand>& instances) {
  std::vector<double> r;
  for (const Integrand& f : instances) r.push_back(f.reference);
  return r;
}

std::string g(double v, int digits = 17) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.*g", digits, v);
  return buf;
}

std::string csvHeader(vk::Context& ctx, const Config& c) {
  return "# stochspec " + std::string(STOCHSPEC_VERSION) + " (" + kGitCommit + ")\n# device: " + ctx.info.name + " (" +
         ctx.info.driver + " " + ctx.info.driverInfo + ")\n# command: " + commandLine() +
         "\n# realizations per instance: " + std::to_string(c.m) + "  instances: " + std::to_string(c.instances) +
         "  seed: " + std::to_string(c.seed) +
         "\n# rel_error = mean over instances of (mean estimate / analytic - 1); rel_variance = mean over instances "
         "of (unbiased variance / mean^2)\n";
}

nlohmann::json manifestJson(vk::Context& ctx, const Config& c, double wallMs, double gpuMs, nlohmann::json outputs) {
  std::vector<std::string> integrands;
  for (IntegrandFamily f : c.integrands) integrands.push_back(integrandName(f));
  return provenanceJson(&ctx.info, {{"experiment", c.name},
                                    {"description", c.description},
                                    {"config",
                                     {{"kind", c.kind},
                                      {"strategies", c.strategies},
                                      {"integrands", integrands},
                                      {"n", c.ns},
                                      {"realizations_per_instance", c.m},
                                      {"instances", c.instances},
                                      {"seed", c.seed},
                                      {"zone_k", c.params.zoneK},
                                      {"betas", c.betas},
                                      {"sigmas", c.sigmas}}},
                                    {"timings", {{"wall_ms", wallMs}, {"device_submissions_ms", gpuMs}}},
                                    {"outputs", outputs}});
}

void runPlot(const Config& c, const std::filesystem::path& outDir, const std::string& what) {
  if (c.plotScript.empty()) return;
  const std::string png = (outDir / (c.name + ".png")).string();
  runPlotScript(c.plotScript, {what, png, (outDir / (c.name + ".csv")).string(), "--title", c.plotTitle});
  std::fprintf(stderr, "stochspec: wrote %s\n", png.c_str());
}

// Where a (strategy, test case) disagreeing with the paper is discussed: a sentence after its numbers.
using DisagreementNote = std::function<std::string(const std::string& key, IntegrandFamily testcase)>;

// convergence.csv and convergence.md: the slopes fits[s][k] of strategy s on test case k beside Figure 6's.
void writeConvergenceReport(vk::Context& ctx, const Config& c, const std::vector<std::vector<SlopeFit>>& fits,
                            const std::filesystem::path& outDir, const DisagreementNote& note) {
  std::ostringstream conv, md;
  conv << csvHeader(ctx, c)
       << "# slope: weighted least squares of log rel_variance on log N; slope_se scaled by sqrt(chi2/dof) when > 1\n"
       << "strategy,testcase,slope,slope_se,n_min,n_max,paper_slope\n";
  md << "# Convergence of the variance, O(N^slope): this suite beside the paper's Figure 6\n\n"
     << "Device: " << ctx.info.name << " (" << ctx.info.driver << " " << ctx.info.driverInfo << "). " << c.m
     << " realizations × " << c.instances << " instances per test case, N ∈ {";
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
      conv << csvKey(key) << "," << integrandName(c.integrands[k]) << "," << g(fit.slope) << "," << g(fit.slopeSe)
           << "," << c.ns.front() << "," << c.ns.back() << "," << (std::isnan(p) ? std::string() : g(p)) << "\n";
      md << " " << g(fit.slope, 3) << " ± " << g(fit.slopeSe, 2) << " | " << (std::isnan(p) ? "–" : g(p, 5)) << " |";
      if (!std::isnan(p) && std::abs(fit.slope - p) > 2 * fit.slopeSe)
        notes.push_back("- **" + key + ", " + integrandName(c.integrands[k]) + "**: ours " + g(fit.slope, 3) + " ± " +
                        g(fit.slopeSe, 2) + ", paper " + g(p, 5) + " (" + g(std::abs(fit.slope - p) / fit.slopeSe, 2) +
                        " SE). " + note(key, c.integrands[k]));
    }
    md << "\n";
  }
  md << "\n## Disagreements by more than 2 standard errors\n\n";
  if (notes.empty()) md << "None.\n";
  for (const std::string& n : notes) md << n << "\n";
  writeTextFile(outDir / "convergence.csv", conv.str());
  writeTextFile(outDir / "convergence.md", md.str());
}

int runConvergence(vk::Context& ctx, const Config& c, const std::filesystem::path& outDir) {
  const auto start = std::chrono::steady_clock::now();
  Integrator integrator(ctx);
  std::vector<std::vector<Integrand>> integrands;
  for (IntegrandFamily f : c.integrands) integrands.push_back(instancesOf(f, c));
  std::ostringstream csv;
  csv << csvHeader(ctx, c)
      << "strategy,testcase,n,rel_error,rel_error_se,rel_variance,rel_variance_log_se,mean_error,mean_error_se\n";
  // summaries[strategy][integrand] over ns
  std::vector<std::vector<std::vector<EstimateSummary>>> summaries(c.strategies.size());
  Progress progress(c.name);
  int done = 0;
  const int steps = int(c.strategies.size() * c.ns.size());
  for (std::size_t s = 0; s < c.strategies.size(); ++s) {
    summaries[s].resize(integrands.size());
    for (int n : c.ns) {
      progress.update(done++, steps);
      const auto est = integrator.estimate(validatedRun(c.strategies[s], n, c.seed), c.m, integrands);
      for (std::size_t k = 0; k < integrands.size(); ++k) {
        const EstimateSummary e = summarizeEstimates(est[k], c.m, references(integrands[k]));
        summaries[s][k].push_back(e);
        csv << csvKey(c.strategies[s]) << "," << integrandName(c.integrands[k]) << "," << n << "," << g(e.relError)
            << "," << g(e.relErrorSe) << "," << g(e.relVariance) << "," << g(e.relVarianceLogSe) << ","
            << g(e.meanError) << "," << g(e.meanErrorSe) << "\n";
      }
    }
    std::fprintf(stderr, "stochspec: %s: %zu values of N done\n", c.strategies[s].c_str(), c.ns.size());
  }
  writeTextFile(outDir / (c.name + ".csv"), csv.str());
  nlohmann::json outputs = {{"estimates_csv", c.name + ".csv"}};
  if (c.slopes) {
    std::vector<std::vector<SlopeFit>> fits(c.strategies.size());
    for (std::size_t st = 0; st < c.strategies.size(); ++st)
      for (std::size_t k = 0; k < integrands.size(); ++k)
        fits[st].push_back(fitSubset(c.ns, summaries[st][k], c.ns, true));
    writeConvergenceReport(ctx, c, fits, outDir, [](const std::string&, IntegrandFamily) {
      return std::string("Its causes are tested by `stochspec run experiments/fig6-hypotheses.toml` (hypotheses.md).");
    });
    outputs["convergence_csv"] = "convergence.csv";
    outputs["convergence_md"] = "convergence.md";
  }
  const double wallMs = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  if (!c.plotScript.empty()) outputs["png"] = c.name + ".png";
  writeJsonFile(outDir / (c.name + ".json"), manifestJson(ctx, c, wallMs, integrator.gpuMs(), outputs));
  std::fprintf(stderr, "stochspec: %s: %.1f s on %s\n", c.name.c_str(), wallMs / 1000, ctx.info.name.c_str());
  return 0;
}

// The tests of Figure 6's disagreements (kind "hypotheses"): the baseline as fig6.toml, then each hypothesis for
// every (strategy, test case) whose baseline slope is more than 2 SE from the paper's. Estimates are made once
// per (sampler, N) for all the baseline's instances; a hypothesis with fewer instances uses the first ones.
int runHypotheses(vk::Context& ctx, const Config& c, const std::filesystem::path& outDir) {
  const auto start = std::chrono::steady_clock::now();
  Integrator integrator(ctx);
  std::vector<std::vector<Integrand>> integrands;
  for (IntegrandFamily f : c.integrands) integrands.push_back(instancesOf(f, c));
  std::map<std::pair<std::string, int>, std::vector<std::vector<double>>> estimates;
  auto summariesOf = [&](const std::string& key, const std::vector<int>& ns, int instances) {
    std::vector<std::vector<EstimateSummary>> out(integrands.size());
    for (int n : ns) {
      auto& est = estimates[{key, n}];
      if (est.empty()) est = integrator.estimate(validatedRun(key, n, c.seed), c.m, integrands);
      for (std::size_t k = 0; k < integrands.size(); ++k) {
        const std::vector<double> first(est[k].begin(), est[k].begin() + std::ptrdiff_t(instances) * c.m);
        const std::vector<Integrand> used(integrands[k].begin(), integrands[k].begin() + instances);
        out[k].push_back(summarizeEstimates(first, c.m, references(used)));
      }
    }
    std::fprintf(stderr, "stochspec: %s: %zu values of N done\n", key.c_str(), ns.size());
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
      const std::string key = canonicalKey(parseSamplerKey(variantKey(h, strategy)));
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
  csv << csvHeader(ctx, c) << "# z = (slope - paper) / slope_se; verdict: reproduces (|z| <= 2, slope moved at least "
      << "half way to the paper's), wider-error (|z| <= 2 only by a larger slope_se), no\n"
      << hypothesesCsvHeader();
  for (const HypothesisRow& r : rows) csv << hypothesesCsvRow(r);
  preamble << "# Figure 6's disagreements with the paper, tested by experiment\n\n"
           << "Produced by `" << commandLine() << "` (stochspec " << STOCHSPEC_VERSION << ", " << kGitCommit << ") on "
           << ctx.info.name << " (" << ctx.info.driver << " " << ctx.info.driverInfo << "). Baseline: " << c.m
           << " realizations × " << c.instances << " instances per test case, N ∈ {";
  for (std::size_t i = 0; i < c.ns.size(); ++i) preamble << (i ? ", " : "") << c.ns[i];
  preamble << "}, seed " << c.seed << ", weighted least squares (as experiments/fig6.toml). For each (strategy, "
           << "test case) whose baseline slope is more than 2 SE from the paper's, every hypothesis about that "
           << "strategy is refitted; z = (slope − paper) / SE. A hypothesis *reproduces* the paper's slope when "
           << "|z| ≤ 2 and it moved the slope at least half way from the baseline's to the paper's; *wider-error* "
           << "when |z| ≤ 2 only because its SE is larger. Rows: hypotheses.csv. Method: docs/hypotheses.md.\n";
  writeTextFile(outDir / "hypotheses.csv", csv.str());
  writeTextFile(outDir / "hypotheses.md", hypothesesMarkdown(preamble.str(), rows, c.hypotheses));
  writeConvergenceReport(ctx, c, fits, outDir, [&](const std::string& key, IntegrandFamily f) {
    return "Tested (hypotheses.md): " + conclusions[{key, integrandName(f)}];
  });
  const double wallMs = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  writeJsonFile(outDir / (c.name + ".json"), manifestJson(ctx, c, wallMs, integrator.gpuMs(),
                                                          {{"hypotheses_csv", "hypotheses.csv"},
                                                           {"hypotheses_md", "hypotheses.md"},
                                                           {"convergence_csv", "convergence.csv"},
                                                           {"convergence_md", "convergence.md"}}));
  std::fprintf(stderr, "stochspec: %s: %.1f s on %s\n", c.name.c_str(), wallMs / 1000, ctx.info.name.c_str());
  return 0;
}

// Eq 3–5 for a trig integrand (instance 0): measured on the device with `seed`, predicted from the spectra of
// M independent realizations (seed + 1) at the integrand's frequencies.
void runPrediction(vk::Context& ctx, const Config& c, const std::filesystem::path& outDir, Integrator& integrator) {
  const Integrand f = makeIntegrand(IntegrandFamily::trig, c.seed, 0, c.params);
  const auto terms = trigSpectrum(f);
  std::ostringstream csv, md;
  csv << csvHeader(ctx, c) << "# error = F - I = sum over w of fhat(-w) S(w) (eq 3); the paper's Delta = I - F\n"
      << "strategy,n,bias,bias_se,bias_eq4,bias_eq4_se,variance,variance_eq5,variance_exact\n";
  md << "# Bias and variance predicted from sampling spectra (eq 4, 5)\n\n"
     << "Integrand: trig instance 0 (seed " << c.seed << "), " << f.terms.size() << " cosine/sine pairs with "
     << "|ω|∞ ≤ " << c.params.trigBand << ", the first three on the aliases (B,0), (0,B), (B,B). Measured: " << c.m
     << " device estimates; predicted: spectra of " << c.m << " independent realizations (seed " << c.seed + 1
     << "). Exact variance = Σ_ω Σ_ω' f̂(−ω) f̂(−ω')* Cov(S(ω), S(ω')), i.e. eq 5 plus every cross-covariance.\n\n"
     << "| strategy | N | bias (measured) | bias eq 4 | variance (measured) | eq 5 | exact | eq 5 / exact |\n"
     << "|---|---|---|---|---|---|---|---|\n";
  for (const std::string& key : c.strategies)
    for (int n : c.ns) {
      const auto est = integrator.estimate(validatedRun(key, n, c.seed), c.m, {{f}});
      const EstimateSummary s = summarizeEstimates(est[0], c.m, {f.reference});
      double variance = 0;
      for (double e : est[0]) variance += std::pow(e - f.reference - s.meanError, 2) / (c.m - 1);
      const SpectralPrediction p = predictFromSpectra(terms, samplePoints(ctx, validatedRun(key, n, c.seed + 1), c.m));
      csv << csvKey(key) << "," << n << "," << g(s.meanError) << "," << g(s.meanErrorSe) << "," << g(p.bias) << ","
          << g(p.biasSe) << "," << g(variance) << "," << g(p.varianceEq5) << "," << g(p.varianceExact) << "\n";
      md << "| " << key << " | " << n << " | " << g(s.meanError, 3) << " ± " << g(s.meanErrorSe, 2) << " | "
         << g(p.bias, 3) << " ± " << g(p.biasSe, 2) << " | " << g(variance, 3) << " | " << g(p.varianceEq5, 3) << " | "
         << g(p.varianceExact, 3) << " | "
         << (p.varianceExact > 1e-20 ? g(p.varianceEq5 / p.varianceExact, 3) : std::string("–")) << " |\n";
    }
  writeTextFile(outDir / "prediction.csv", csv.str());
  writeTextFile(outDir / "prediction.md", md.str());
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
int runFig10(vk::Context& ctx, const Config& c, const std::filesystem::path& outDir) {
  const auto start = std::chrono::steady_clock::now();
  Integrator integrator(ctx);
  const std::vector<Integrand> plates = instancesOf(IntegrandFamily::zonePlate, c);
  const std::vector<double> refs = references(plates);
  const int n = c.ns.at(0);
  auto measure = [&](const std::string& key) {
    const auto est = integrator.estimate(validatedRun(key, n, c.seed), c.m, {plates});
    double bias = 0, biasVar = 0, variance = 0;
    for (int i = 0; i < c.instances; ++i) {
      const std::vector<double> part(est[0].begin() + i * c.m, est[0].begin() + (i + 1) * c.m);
      const EstimateSummary s = summarizeEstimates(part, c.m, {refs[std::size_t(i)]});
      bias += std::abs(s.meanError) / c.instances;
      biasVar += s.meanErrorSe * s.meanErrorSe / (c.instances * c.instances);
      variance += s.meanErrorSe * s.meanErrorSe * c.m / c.instances;
    }
    return std::array<double, 3>{bias, std::sqrt(biasVar), variance};
  };
  std::ostringstream csv;
  csv << csvHeader(ctx, c) << "# zone plate f = (1 + cos(2 pi k |x - c|^2))/2, k = " << c.params.zoneK
      << ", centre c random per instance in [1/4, 3/4]^2; N = " << n
      << "\n# bias = mean over instances of |mean estimate - analytic| (its noise floor is about 0.8 sqrt(variance / "
         "M));"
         " variance = mean over instances\n"
      << "strategy,beta,sigma,bias,bias_se,variance\n";
  const auto w = int(c.sigmas.size()), h = int(c.betas.size());
  std::vector<float> biasImage, varianceImage;
  for (double beta : c.betas)
    for (double sigma : c.sigmas) {
      const std::string key = canonicalKey(parseSamplerKey("ugjitter:" + g(beta) + "," + g(sigma)));
      const auto r = measure(key);
      csv << csvKey(key) << "," << g(beta) << "," << g(sigma) << "," << g(r[0]) << "," << g(r[1]) << "," << g(r[2])
          << "\n";
      biasImage.push_back(float(r[0]));
      varianceImage.push_back(float(r[2]));
    }
  const auto ref = measure(c.referenceStrategy);
  csv << c.referenceStrategy << ",,," << g(ref[0]) << "," << g(ref[1]) << "," << g(ref[2]) << "\n";
  writeTextFile(outDir / (c.name + ".csv"), csv.str());
  writeExr(outDir / (c.name + ".exr"), w, h, biasImage, varianceImage,
           "pixel (x, y) = (sigma index, beta index) of " + c.name + ".csv; channels bias, variance");
  const double wallMs = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  nlohmann::json outputs = {{"csv", c.name + ".csv"}, {"exr", c.name + ".exr"}};
  if (!c.plotScript.empty()) outputs["png"] = c.name + ".png";
  writeJsonFile(outDir / (c.name + ".json"), manifestJson(ctx, c, wallMs, integrator.gpuMs(), outputs));
  return 0;
}

std::vector<std::string> splitKeys(const std::string& s) {
  std::vector<std::string> out;
  std::stringstream in(s);
  for (std::string k; std::getline(in, k, ',');) {
    // A comma also separates parameters (ugjitter:1,0.25): a piece that starts with a digit continues the key.
    if (!out.empty() && !k.empty() && (std::isdigit(static_cast<unsigned char>(k[0])) || k[0] == '.'))
      out.back() += "," + k;
    else
      out.push_back(k);
  }
  return out;
}

// Runs a validated configuration: bias and variance per strategy and N (fig 5, 6), the fig 10 sweep or the
// Figure 6 hypotheses.
int runIntegration(const GlobalOptions& global, const Config& c, const std::filesystem::path& outDir) {
  ensureWritableDir(outDir);
  const int code = withContext(global, [&](vk::Context& ctx) {
    if (c.kind == "fig10") return runFig10(ctx, c, outDir);
    if (c.kind == "hypotheses") return runHypotheses(ctx, c, outDir);
    const int r = runConvergence(ctx, c, outDir);
    if (c.predict) {
      Integrator integrator(ctx);
      runPrediction(ctx, c, outDir, integrator);
    }
    return r;
  });
  if (code == 0) runPlot(c, outDir, c.kind == "fig10" ? "fig10" : "fig5");
  return code;
}

}  // namespace

int runIntegrationFile(const GlobalOptions& global, const FileOptions& options) {
  Config c = loadIntegrateExperiment(options.file);
  if (!options.plotScript.empty()) c.plotScript = options.plotScript;
  if (options.noPlot) c.plotScript.clear();
  return runIntegration(
      global, c,
      options.out.empty() ? std::filesystem::path(outputRoot()) / "integration" : std::filesystem::path(options.out));
}

Command addIntegrateCommand(CLI::App& app, const GlobalOptions& global) {
  CLI::App* cmd =
      app.add_subcommand("integrate", "Integration experiments: bias, variance, convergence (Fig 5, 6, 10)");
  auto options = std::make_shared<FileOptions>();
  auto keys = std::make_shared<std::string>(), integrand = std::make_shared<std::string>("I");
  auto ns = std::make_shared<std::vector<long long>>(std::vector<long long>{256});
  auto m = std::make_shared<long long>(50), instances = std::make_shared<long long>(10);
  auto seed = std::make_shared<long long>(1);
  auto predict = std::make_shared<bool>(false);
  cmd->add_option("experiment", options->file, "Experiment TOML (experiments/fig5.toml, fig6.toml, fig10.toml)")
      ->check(nonEmptyPath("the experiment file"));
  // The settings of an ad-hoc run; an experiment file has its own.
  const std::vector<CLI::Option*> adHoc = {
      cmd->add_option("-s,--sampler", *keys, "Sampler keys, comma-separated (random,jitter,gjitter:0.25)"),
      cmd->add_option("--integrand", *integrand, "I, II, III, zoneplate, trig or gauss")->capture_default_str(),
      cmd->add_option("-n,--points", *ns, "Points per realization (several allowed)")
          ->check(inBound(kPointsBound))
          ->capture_default_str(),
      cmd->add_option("-m,--realizations", *m, "Realizations per instance")
          ->check(inBound(kVarianceRealizationsBound))
          ->capture_default_str(),
      cmd->add_option("--instances", *instances, "Random instances of the integrand")
          ->check(inBound(kInstancesBound))
          ->capture_default_str(),
      cmd->add_option("--seed", *seed, "Seed of integrands and points")
          ->check(inBound(kSeedBound))
          ->capture_default_str(),
      cmd->add_flag("--predict", *predict, "Also predict bias and variance from spectra (eq 4, 5; trig only)")};
  cmd->add_flag("--no-plot", options->noPlot, "Skip the experiment's plot script");
  addPlotScriptOption(cmd, std::shared_ptr<std::string>(options, &options->plotScript));
  addOutOption(cmd, std::shared_ptr<std::string>(options, &options->out),
               "Output folder (default " + outputRoot() + "/integration, or " + outputRoot() + "/integrate)");
  return [=, &global] {
    if (!options->file.empty()) {
      requireVerb(options->file, parseExperimentFile(options->file), "integrate");
      for (const CLI::Option* o : adHoc)
        if (o->count() > 0)
          throw Error(Exit::usage, o->get_name() + " does not apply to an experiment file (" + options->file +
                                       " sets its own strategies, N, M, instances and seed): edit the file, or "
                                       "leave the file out for an ad-hoc run");
      return runIntegrationFile(global, *options);
    }
    if (keys->empty()) throw Error(Exit::usage, "integrate needs an experiment file or -s KEYS");
    if (!options->plotScript.empty()) throw Error(Exit::usage, "--plot-script needs an experiment file");
    Config c;
    c.name = "integrate";
    c.strategies = splitKeys(*keys);
    c.integrands = {parseIntegrandFamily(*integrand)};
    for (long long n : *ns) c.ns.push_back(int(n));
    c.m = int(*m);
    c.instances = int(*instances);
    c.seed = std::uint32_t(*seed);
    c.predict = *predict;
    c.slopes = ns->size() >= 3;
    validateIntegrateExperiment(c);
    return runIntegration(
        global, c,
        options->out.empty() ? std::filesystem::path(outputRoot()) / "integrate" : std::filesystem::path(options->out));
  };
}

}  // namespace stochspec
