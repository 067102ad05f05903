#include "bench/bench.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <complex>
#include <cstdio>
#include <ctime>
#include <map>
#include <optional>
#include <set>

#include "common/rng.h"
#include "common/scope_exit.h"
#include "io/manifest.h"
#include "shared.h"
#include "spectrum/accumulator.h"
#include "spectrum/reference.h"
#include "vk/buffer.h"
#include "vk/program.h"
#include "vk/timer.h"

namespace stochspec {
namespace {

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.size() % 2 ? v[v.size() / 2] : 0.5 * (v[v.size() / 2 - 1] + v[v.size() / 2]);
}

// Largest and RMS error over the error frequencies, and the frequency of the largest.
struct ErrorStat {
  double max = 0, sumSq = 0;
  int count = 0;
  std::string worst;
  void add(double e, int wx, int wy) {
    sumSq += e * e, ++count;
    if (e > max || worst.empty()) max = e, worst = "(" + std::to_string(wx) + ", " + std::to_string(wy) + ")";
  }
  double rms() const { return count > 0 ? std::sqrt(sumSq / count) : 0.0; }
};

// Frequencies for the error measurement: DC, the corners and edges (where a rounded phase is worst) and
// seeded random ones; the fp64 direct sum over all of them costs F·N·M sin/cos pairs.
std::vector<std::pair<int, int>> errorFrequencies(int k, std::uint32_t seed, int count) {
  const int h = k / 2;
  std::vector<std::pair<int, int>> w = {{0, 0}, {-h, -h}, {h - 1, h - 1}, {-h, h - 1}, {h - 1, 0}, {0, -h}, {1, 0}};
  for (std::uint32_t i = 0; int(w.size()) < count; ++i) {
    const auto r = randomWords(seed, 0xfffffffdu, i, 9);
    w.push_back({int(r[0] % std::uint32_t(k)) - h, int(r[1] % std::uint32_t(k)) - h});
  }
  return w;
}

struct Reference {
  std::vector<std::pair<int, int>> omegas;
  std::vector<SpectrumStats> stats;  // one 1×1 statistics per ω
};

Reference referenceAt(const PointSet& points, int k, std::uint32_t seed, int count) {
  Reference ref;
  ref.omegas = errorFrequencies(k, seed, count);
  for (const auto& [wx, wy] : ref.omegas) {
    Welford w;
    for (int r = 0; r < points.realizations; ++r) {
      const auto s = directSpectrum(points, r, wx, wy);
      w.add(s.real(), s.imag());
    }
    ref.stats.push_back(finalize(1, points.n, {w}));
  }
  return ref;
}

PointSet singlePointSet(std::vector<std::uint32_t> xy) {
  PointSet p;
  p.n = int(xy.size() / 2);
  p.realizations = 1;
  p.xy = std::move(xy);
  return p;
}

}  // namespace

std::string BenchMode::name() const {
  if (method == Method::direct) return precisionName(precision);
  char t[16];
  std::snprintf(t, sizeof t, "%.0e", tolerance);
  return std::string(precision == Precision::fp64 ? "nufft64-" : "nufft32-") + t +
         (upsampling == Upsampling::automatic ? "" : std::string("-s") + upsamplingName(upsampling));
}

namespace {
// Largest |S(ω) − expected(ω)| over the grid for a one-realization set.
template <class Expected>
double maxDeviation(vk::Context& ctx, const PointSet& set, const BenchMode& mode, Expected expected, int k = 512) {
  SpectrumOptions o;
  o.k = k;
  o.precision = mode.precision;
  o.method = mode.method;
  o.tolerance = mode.tolerance;
  o.upsampling = mode.upsampling;
  o.nufftFp32 = true;  // a row runs the arithmetic it is named by
  const SpectrumStats s = computeSpectrumOfPoints(ctx, set, o).stats;
  double worst = 0;
  for (int wy = -k / 2; wy < k / 2; ++wy)
    for (int wx = -k / 2; wx < k / 2; ++wx) {
      const std::size_t i = s.index(wx, wy);
      const std::complex<double> e = expected(wx, wy);
      worst = std::max(worst, std::hypot(s.meanRe[i] - e.real(), s.meanIm[i] - e.imag()));
    }
  return worst;
}

// One run of M, then shards of M/n run one after another on this device and merged on the host: what sharding
// costs beyond the work itself (inside one process: a shard's process start is not counted). Not --quick, each
// shard holds 64 realizations, so its submissions are as large as the single run's: smaller ones cost more per
// realization on lavapipe (W3 in 5s: +22 % GPU time against 20s), which is the batch size's cost, not sharding's.
nlohmann::json benchSharding(vk::Context& ctx, const BenchOptions& options) {
  constexpr int kShards = 4;
  const BenchWorkload w = options.quick ? benchWorkloads(true).back() : BenchWorkload{"W2", 1024, kShards * 64};
  const SamplerRun run{parseSamplerKey("random"), w.n, options.seed};
  SpectrumOptions o;
  o.k = options.k;
  o.realizations = w.realizations;
  const int shards = std::min(kShards, w.realizations);
  const SpectrumResult single = computeSpectrum(ctx, run, o);
  double shardedWall = 0, shardedSpectrum = 0;
  Accumulator merged{o.k, 0, std::vector<double>(4 * Accumulator::elements(o.k), 0.0)};
  std::vector<SpectrumResult> parts;
  for (int i = 0; i < shards; ++i) {
    SpectrumOptions part = o;
    part.first = int(std::int64_t(w.realizations) * i / shards);
    part.realizations = int(std::int64_t(w.realizations) * (i + 1) / shards) - part.first;
    parts.push_back(computeSpectrum(ctx, run, part));
    shardedWall += parts.back().wallMs;
    shardedSpectrum += parts.back().spectrumMs();
  }
  const auto start = std::chrono::steady_clock::now();
  for (const SpectrumResult& p : parts) mergeInto(merged, p.state);
  const SpectrumStats stats = finalizeAccumulator(merged, w.n);
  const double mergeMs = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  double maxRel = 0;  // the merge against the single run, relative to the periodogram's largest value
  double scale = 0;
  for (double v : single.stats.periodogram) scale = std::max(scale, std::abs(v));
  for (std::size_t i = 0; i < stats.periodogram.size(); ++i)
    maxRel = std::max(maxRel, std::abs(stats.periodogram[i] - single.stats.periodogram[i]) / scale);
  std::fprintf(stderr, "stochspec: bench: %d shards of %s: %.1f ms + merge %.1f ms against %.1f ms in one run\n",
               shards, w.name.c_str(), shardedWall, mergeMs, single.wallMs);
  return {{"workload", w.name},
          {"n", w.n},
          {"k", options.k},
          {"realizations", w.realizations},
          {"shards", shards},
          {"single_batch", single.batch},
          {"shard_batch", parts.front().batch},
          {"single_wall_ms", single.wallMs},
          {"sharded_wall_ms", shardedWall},
          {"merge_ms", mergeMs},
          {"single_spectrum_ms", single.spectrumMs()},
          {"sharded_spectrum_ms", shardedSpectrum},
          {"overhead", (shardedWall + mergeMs) / single.wallMs - 1},
          {"periodogram_max_rel_difference", maxRel},
          {"note", "shards one after another in this process: a shard's process start is not counted"}};
}

}  // namespace

std::vector<BenchWorkload> benchWorkloads(bool quick) {
  if (quick) return {{"W1", 256, 8}, {"W2", 1024, 4}};
  return {{"W1", 256, 20}, {"W2", 1024, 100}, {"W3", 4096, 20}};
}

double measurePeakGflops(vk::Context& ctx) {
  vk::Program program = vk::createProgram(ctx, "fma_peak", 1, sizeof(gpu::PeakPush), {});
  std::uint32_t groups = 256;
  vk::Buffer sink = vk::createBuffer(ctx, groups * 64 * 16, vk::Memory::device);
  ScopeExit release([&] {
    vk::destroyBuffer(ctx, sink);
    vk::destroyProgram(ctx, program);
  });
  // llvmpipe silently ends an invocation's loops after 65 535 back-edges in all (docs/render.md): past
  // this many iterations (4 per trip) the work grows by more workgroups instead, or the peak would be inflated.
  constexpr std::uint32_t kMaxIterations = 4 * 16384;
  double best = 0;
  gpu::PeakPush push{64};
  // Scale the work until one dispatch takes ≥ 300 ms (vkpeak's rule), then keep the best of three.
  for (int attempt = 0; attempt < 24; ++attempt) {
    vk::GpuTimer t(ctx, 4);
    vk::submitAndWait(ctx, [&](VkCommandBuffer cmd) {
      t.reset(cmd);
      vk::dispatch(ctx, cmd, program, {&sink}, &push, groups);
      t.mark(cmd, "peak");
    });
    t.collect();
    const double ms = t.totalsMs().at("peak");
    const double gflops = 64.0 * push.iterations * groups * 64 / (ms * 1e6);
    if (ms >= 300) {
      best = std::max(best, gflops);
      if (attempt >= 2 && best > 0) break;
    } else if (push.iterations < kMaxIterations) {
      push.iterations *= 2;
    } else {
      groups *= 2;
      vk::destroyBuffer(ctx, sink);
      sink = vk::createBuffer(ctx, std::uint64_t(groups) * 64 * 16, vk::Memory::device);
    }
  }
  return best;
}

std::vector<HardCaseResult> benchHardCases(vk::Context& ctx, const BenchMode& mode) {
  std::vector<HardCaseResult> out;
  // A NUFFT row is held to its promise, 10ε at every frequency, in place of the direct modes' bounds.
  const auto bound = [&](double direct) { return mode.method == Method::nufft ? 10 * mode.tolerance : direct; };
  // Case 2: one point at (½, ½): S = (−1)^(ωx+ωy) at every frequency.
  out.push_back({"one point at (1/2, 1/2)",
                 maxDeviation(ctx, singlePointSet({0x80000000u, 0x80000000u}), mode,
                              [](int wx, int wy) { return std::complex<double>((wx + wy) % 2 ? -1.0 : 1.0, 0.0); }),
                 bound(1e-6)});
  // Case 3: x = 1 − 2⁻²⁴ against the fp64 phasor of the same point.
  constexpr std::uint32_t u = 0xffffff00u;
  out.push_back({"x = 1 - 2^-24",
                 maxDeviation(ctx, singlePointSet({u, u}), mode,
                              [](int wx, int wy) { return referencePhasor(wx, u) * referencePhasor(wy, u); }),
                 bound(1e-6)});
  // Case 4: 64×64 centred grid, N = 4096: |S| = 1 with sign (−1)^(a+b) at the aliases ω = 64(a, b), 0 elsewhere.
  std::vector<std::uint32_t> grid;
  for (std::uint32_t y = 0; y < 64; ++y)
    for (std::uint32_t x = 0; x < 64; ++x) grid.insert(grid.end(), {(2 * x + 1) << 25, (2 * y + 1) << 25});
  out.push_back({"64x64 grid aliases",
                 maxDeviation(ctx, singlePointSet(grid), mode,
                              [](int wx, int wy) {
                                if (wx % 64 || wy % 64) return std::complex<double>(0, 0);
                                return std::complex<double>((wx / 64 + wy / 64) % 2 ? -1.0 : 1.0, 0.0);
                              }),
                 bound(2e-6)});
  // Case 11: 65 536 copies of one point (K = 128): every chunk's sum is the same number, so fp32 chunk sums
  // accumulate their rounding; |S| = 1 with the point's phase.
  const std::uint32_t px = 0x12345678u, py = 0xdeadbeefu;
  std::vector<std::uint32_t> copies;
  for (int j = 0; j < 65536; ++j) copies.insert(copies.end(), {px, py});
  out.push_back({"65536 copies of one point",
                 maxDeviation(
                     ctx, singlePointSet(copies), mode,
                     [&](int wx, int wy) { return referencePhasor(wx, px) * referencePhasor(wy, py); }, 128),
                 bound(1e-6)});
  return out;
}

namespace {
// The direct modes, then the NUFFT at options.tolerances or, by default (not with --quick), at
// ε ∈ {1e-2, 1e-4, 1e-6} in fp32 and {1e-6, 1e-9, 1e-12} in fp64.
std::vector<BenchMode> benchModes(const BenchOptions& options) {
  std::vector<BenchMode> modes;
  if (options.direct)
    for (Precision p : kPrecisions) modes.push_back({p});
  if (!options.nufft) return modes;
  for (double eps : nufftTolerances(options))
    for (Upsampling sigma : options.upsamplings) {
      modes.push_back(
          {eps >= kNufftMinTolerance32 ? Precision::exact32acc64 : Precision::fp64, Method::nufft, eps, sigma});
      // The default ladder's 1e-6 also in fp64: what exact32-acc64 runs where that is cheaper (at σ = 1.25,
      // chooseNufftArithmetic), the rows nufft64-1e-06.
      if (options.tolerances.empty() && eps == kNufftMinTolerance32)
        modes.push_back({Precision::fp64, Method::nufft, eps, sigma});
    }
  return modes;
}

// A NUFFT row at a σ that does not reach its ε is listed as unsupported (nufft.h, upsamplingReaches).
bool reaches(const BenchMode& mode) {
  return mode.method != Method::nufft ||
         upsamplingReaches(mode.upsampling, mode.tolerance, mode.precision == Precision::fp64);
}
}  // namespace

std::vector<double> nufftTolerances(const BenchOptions& options) {
  if (!options.tolerances.empty()) return options.tolerances;
  if (options.quick) return {};
  return {1e-2, 1e-4, 1e-6, 1e-9, 1e-12};
}

CostModel fitCostModel(const nlohmann::json& rows, const std::string& device) {
  CostModel model = builtinCostModel();
  std::map<std::string, int> directN;  // the most points a direct mode's row had
  std::map<bool, std::vector<NufftCost>> perRow;
  for (const auto& r : rows) {
    if (r["status"] != "ok") continue;
    const int n = r["n"].get<int>(), k = r["k"].get<int>(), m = r["realizations"].get<int>();
    const double ms = r["time_per_realization_ms"].get<double>();
    if (r["method"] == "direct") {
      const std::string mode = r["mode"].get<std::string>();
      if (n <= directN[mode]) continue;
      directN[mode] = n;
      model.directNs[mode] = ms * 1e6 / (double(n) * (k / 2 + 1) * (k / 2 + 1));
      continue;
    }
    // Stage times are summed over the realizations of the last repetition.
    const auto stage = [&](const char* name) { return r["stage_ms"].value(name, 0.0) * 1e6 / m; };
    const double nf = r["nufft_fine_grid"].get<int>(), nf2 = nf * nf, w = r["nufft_width"].get<int>();
    perRow[r["mode"].get<std::string>().rfind("nufft64", 0) == 0].push_back(
        {stage("fft") / (nf2 * std::log2(nf2)), (stage("convert") + stage("deconvolve")) / nf2,
         stage("spread") / (double(n) * w * w)});
  }
  std::string fitted, builtIn;
  const auto add = [](std::string& list, const std::string& name) { list += (list.empty() ? "" : ", ") + name; };
  for (const auto& [mode, ns] : model.directNs) add(directN.count(mode) ? fitted : builtIn, mode);
  for (const auto& entry : perRow) {
    const bool fp64 = entry.first;
    const std::vector<NufftCost>& costs = entry.second;  // a named variable: clang 14 cannot capture a binding
    const auto middle = [&costs](double NufftCost::*stage) {
      std::vector<double> v;
      for (const NufftCost& c : costs) v.push_back(c.*stage);
      return median(v);
    };
    (fp64 ? model.nufft64 : model.nufft32) = {middle(&NufftCost::fftNs), middle(&NufftCost::gridNs),
                                              middle(&NufftCost::spreadNs)};
  }
  for (const bool fp64 : {false, true}) add(perRow.count(fp64) ? fitted : builtIn, fp64 ? "nufft64" : "nufft32");
  model.source = "stochspec bench on " + device + "; fitted: " + (fitted.empty() ? "none" : fitted) +
                 (builtIn.empty() ? "" : "; built in: " + builtIn);
  return model;
}

nlohmann::json runBench(vk::Context& ctx, const BenchOptions& options) {
  const double peak = measurePeakGflops(ctx);
  std::fprintf(stderr, "stochspec: bench: device peak %.1f GFLOP/s (fma_peak)\n", peak);
  nlohmann::json rows = nlohmann::json::array();
  std::vector<BenchWorkload> workloads = benchWorkloads(options.quick);
  // W4 (docs/nufft.md): N = 65 536, where the NUFFT pays; of the direct modes only exact32 runs there (the others
  // take seconds per realization on lavapipe).
  if (!options.quick && (options.nufft || options.direct)) workloads.push_back({"W4", 65536, 4});
  for (const BenchWorkload& w : workloads) {
    SamplerRun run{parseSamplerKey("random"), w.n, options.seed};
    std::optional<Reference> ref;
    for (const BenchMode& bm : benchModes(options)) {
      const Precision precision = bm.precision;
      const std::string modeName = bm.name();
      if (needsFloat64(precision) && !ctx.info.float64) {
        rows.push_back({{"name", "spectrum/" + modeName + "/" + w.name},
                        {"status", "unsupported"},
                        {"reason", "device lacks shaderFloat64"}});
        continue;
      }
      if (!reaches(bm)) {
        rows.push_back({{"name", "spectrum/" + modeName + "/" + w.name},
                        {"status", "unsupported"},
                        {"reason", std::string("sigma = ") + upsamplingName(bm.upsampling) + " does not reach eps"}});
        continue;
      }
      if (w.name == "W4" && bm.method == Method::direct && precision != Precision::exact32) {
        rows.push_back({{"name", "spectrum/" + modeName + "/" + w.name},
                        {"status", "skipped"},
                        {"reason", "W4 runs only exact32 of the direct modes (seconds per realization)"}});
        continue;
      }
      SpectrumOptions o;
      o.k = options.k;
      o.realizations = w.realizations;
      o.precision = precision;
      o.method = bm.method;
      o.tolerance = bm.tolerance;
      o.upsampling = bm.upsampling;
      o.nufftFp32 = true;
      o.keepAllPoints = !ref;
      {  // warm-up: pipelines compiled, caches filled
        SpectrumOptions warm = o;
        warm.realizations = 1;
        warm.keepAllPoints = false;
        computeSpectrum(ctx, run, warm);
      }
      std::vector<double> times;
      SpectrumResult last;
      for (int rep = 0; rep < options.repetitions; ++rep) {
        last = computeSpectrum(ctx, run, o);
        times.push_back(last.spectrumMs() / w.realizations);
        // Every mode and repetition draws the same points (same seed): the reference is computed once, from
        // all realizations of the first run that kept them.
        if (!ref) ref = referenceAt(last.points, options.k, options.seed, 512);
        o.keepAllPoints = false;
      }
      // ⟨S⟩ absolute; periodogram and variance relative to max(1, reference).
      ErrorStat mean, periodogram, variance;
      for (std::size_t i = 0; i < ref->omegas.size(); ++i) {
        const auto [wx, wy] = ref->omegas[i];
        const SpectrumStats& r = ref->stats[i];
        const std::size_t j = last.stats.index(wx, wy);
        mean.add(std::hypot(last.stats.meanRe[j] - r.meanRe[0], last.stats.meanIm[j] - r.meanIm[0]), wx, wy);
        periodogram.add(std::abs(last.stats.periodogram[j] - r.periodogram[0]) / std::max(1.0, r.periodogram[0]), wx,
                        wy);
        variance.add(std::abs(last.stats.variance[j] - r.variance[0]) / std::max(1.0, r.variance[0]), wx, wy);
      }
      const double ms = median(times);
      const double k2 = double(options.k) * options.k;
      // Nominal: the direct complex sum over the half plane Hermitian symmetry needs. Executed: what the outer
      // product does, which gets each ±ωx pair from one pair of real × complex sums (half the nominal).
      const double gflops = 8.0 * w.n * (k2 / 2) / (ms * 1e6);
      const double executedGflops = outerProductFlops(w.n, options.k) / (ms * 1e6);
      const bool nufft = bm.method == Method::nufft;
      rows.push_back({{"name", "spectrum/" + modeName + "/" + w.name},
                      {"status", "ok"},
                      {"run_type", "iteration"},
                      {"iterations", options.repetitions},
                      {"real_time", ms},
                      {"time_unit", "ms"},
                      {"mode", modeName},
                      {"method", methodName(bm.method)},
                      {"tolerance", nufft ? bm.tolerance : 0.0},
                      {"nufft_width", nufft ? last.nufft.width : 0},
                      {"nufft_fine_grid", nufft ? last.nufft.fine : 0},
                      {"nufft_upsampling", nufft ? upsamplingName(last.nufft.upsampling) : ""},
                      {"nufft_upsampling_asked", nufft ? upsamplingName(bm.upsampling) : ""},
                      {"stage_ms", last.gpuMs},
                      {"workload", w.name},
                      {"n", w.n},
                      {"realizations", w.realizations},
                      {"k", options.k},
                      {"time_per_realization_ms", ms},
                      {"time_per_realization_ms_all", times},
                      {"throughput_terms_per_s", w.n * k2 / (ms * 1e-3)},
                      // The NUFFT executes no outer product: its flop columns are 0.
                      {"gflops", nufft ? 0.0 : gflops},
                      {"peak_fraction", peak > 0 && !nufft ? gflops / peak : 0.0},
                      {"executed_gflops", nufft ? 0.0 : executedGflops},
                      {"executed_peak_fraction", peak > 0 && !nufft ? executedGflops / peak : 0.0},
                      {"max_error", mean.max},
                      {"rms_error", mean.rms()},
                      {"worst_frequency", mean.worst},
                      {"periodogram_max_rel_error", periodogram.max},
                      {"periodogram_rms_rel_error", periodogram.rms()},
                      {"periodogram_worst_frequency", periodogram.worst},
                      {"variance_max_rel_error", variance.max},
                      {"variance_rms_rel_error", variance.rms()},
                      {"variance_worst_frequency", variance.worst},
                      {"error_frequencies", ref->omegas.size()},
                      {"device", ctx.info.name}});
      std::fprintf(stderr, "stochspec: bench: %-20s %s  %8.2f ms/realization  max error %.2e\n", modeName.c_str(),
                   w.name.c_str(), ms, mean.max);
    }
  }
  const nlohmann::json sharding = benchSharding(ctx, options);
  nlohmann::json hard = nlohmann::json::array();
  for (const BenchMode& bm : benchModes(options)) {
    if ((needsFloat64(bm.precision) && !ctx.info.float64) || !reaches(bm)) continue;
    for (const HardCaseResult& h : benchHardCases(ctx, bm))
      hard.push_back({{"mode", bm.name()},
                      {"case", h.name},
                      {"max_error", h.error},
                      {"tolerance", h.tolerance},
                      {"passed", h.passed()}});
  }
  const CostModel model = fitCostModel(rows, ctx.info.name);
  char date[32];
  const std::time_t now = std::time(nullptr);
  std::strftime(date, sizeof date, "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&now));
  return {
      {"context",
       provenanceJson(
           &ctx.info,
           {{"date", date},
            {"num_cpus", hostJson()["threads"]},
            {"peak_gflops", peak},
            {"peak_method", "fma_peak.comp: 8 independent vec4 a*b+c chains, best of 3 dispatches >= 300 ms"},
            {"error_reference", "fp64 direct sum on the CPU at 512 frequencies (DC, corners, edges, seeded random)"},
            {"flops_counted",
             "gflops: 8 N flops per frequency on the half plane (K^2/2), the direct complex sum; executed_gflops: the "
             "8 N (K/2+1)^2 multiplies and adds the outer product executes; both over the spectrum stage time"},
            {"quick", options.quick}})},
      {"benchmarks", rows},
      {"cost_model", costModelJson(model)},
      {"sharding", sharding},
      {"hard_cases", hard}};
}

namespace {
// The fitted constants, and from them the crossover N of each NUFFT row's ε against each direct mode benched.
std::string costModelMarkdown(const nlohmann::json& bench) {
  const auto& cm = bench["cost_model"];
  const CostModel model = [&] {
    CostModel m;
    for (const auto& [mode, ns] : cm["direct_ns_per_term"].items()) m.directNs[mode] = ns.get<double>();
    for (const auto& [key, cost] : {std::pair{"nufft32", &m.nufft32}, std::pair{"nufft64", &m.nufft64}})
      *cost = {cm[key]["fft_ns"].get<double>(), cm[key]["grid_ns"].get<double>(), cm[key]["spread_ns"].get<double>()};
    return m;
  }();
  char line[256];
  std::string md = "\n## `--method auto`'s cost model, fitted in this run (docs/nufft.md)\n\n" +
                   cm["source"].get<std::string>() +
                   ". `--cost-model bench.json` on `spectrum`, `run` or `analyze` makes `--method auto` use "
                   "these constants.\n\n| constant | ns |\n|---|---|\n";
  for (const auto& [mode, ns] : model.directNs) {
    std::snprintf(line, sizeof line, "| direct %s, per term N·(K/2+1)² | %.3g |\n", mode.c_str(), ns);
    md += line;
  }
  for (const auto& [name, c] : {std::pair{"nufft32", model.nufft32}, std::pair{"nufft64", model.nufft64}}) {
    std::snprintf(line, sizeof line,
                  "| %s FFT, per nf²·log2(nf²) | %.3g |\n| %s convert + deconvolve, per nf² | %.3g |\n| %s "
                  "spreading, per N·w² | %.3g |\n",
                  name, c.fftNs, name, c.gridNs, name, c.spreadNs);
    md += line;
  }
  struct NufftRow {
    bool fp64;
    double tolerance;
    Upsampling asked;
  };
  std::map<std::string, NufftRow> nufftModes;
  std::set<std::string> directModes;
  int k = 0;
  for (const auto& r : bench["benchmarks"]) {
    if (r["status"] != "ok") continue;
    k = r["k"].get<int>();
    if (r["method"] == "direct")
      directModes.insert(r["mode"].get<std::string>());
    else
      nufftModes[r["mode"].get<std::string>()] = {r["mode"].get<std::string>().rfind("nufft64", 0) == 0,
                                                  r["tolerance"].get<double>(),
                                                  parseUpsampling(r.value("nufft_upsampling_asked", "auto"))};
  }
  if (nufftModes.empty() || directModes.empty()) return md;
  std::snprintf(
      line, sizeof line,
      "\n### Crossover: the fewest points N at which the NUFFT is estimated faster (K = %d; a row without -sSIGMA "
      "at its cheaper σ)\n\n| NUFFT |",
      k);
  md += line;
  for (const std::string& d : directModes) md += " vs " + d + " |";
  md += "\n|---|";
  for (std::size_t i = 0; i < directModes.size(); ++i) md += "---|";
  md += "\n";
  for (const auto& entry : nufftModes) {
    const NufftRow& row = entry.second;  // a named variable: clang 14 cannot capture a binding
    md += "| " + entry.first + " |";
    for (const std::string& d : directModes) {
      long long n = 0;  // never, until a σ the row may take crosses over
      for (const Upsampling sigma : {Upsampling::two, Upsampling::fiveFourths}) {
        if ((row.asked != Upsampling::automatic && row.asked != sigma) ||
            !upsamplingReaches(sigma, row.tolerance, row.fp64))
          continue;
        const int w = nufftWidth(row.tolerance, sigma);
        const long long at = crossoverN(model, d, row.fp64, k, nufftFineGrid(k, w, sigma), w);
        if (at > 0 && (n == 0 || at < n)) n = at;
      }
      md += n == 0 ? std::string(" never |") : " " + std::to_string(n) + " |";
    }
    md += "\n";
  }
  return md;
}
}  // namespace

std::string benchMarkdown(const nlohmann::json& bench) {
  const auto& c = bench["context"];
  std::string md = "# stochspec bench on " + c["device"]["name"].get<std::string>() + "\n\n";
  md += "Command: `" + c["command"].get<std::string>() + "` (" + c["date"].get<std::string>() + ", commit " +
        c["tool"]["commit"].get<std::string>() + "); host " + c["host"]["cpu"].get<std::string>() + ", " +
        std::to_string(c["host"]["threads"].get<int>()) +
        " threads. Device peak (same run): " + std::to_string(int(std::lround(c["peak_gflops"].get<double>()))) +
        " GFLOP/s.\n\n";
  md +=
      "| workload | mode | N | M | ms / realization | GFLOP/s | % of peak | executed % of peak | max error ⟨S⟩ | rms "
      "error | worst ω | periodogram rel. max / rms | variance rel. max / rms "
      "|\n|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  char line[512];
  for (const auto& r : bench["benchmarks"]) {
    if (r["status"] != "ok") {
      md += "| | " + r["name"].get<std::string>() + " | " + r["status"].get<std::string>() + ": " +
            r["reason"].get<std::string>() + " |\n";
      continue;
    }
    std::snprintf(line, sizeof line,
                  "| %s | %s | %d | %d | %.2f | %.1f | %.1f | %.1f | %.1e | %.1e | %s | %.1e / %.1e | %.1e / %.1e |\n",
                  r["workload"].get<std::string>().c_str(), r["mode"].get<std::string>().c_str(), r["n"].get<int>(),
                  r["realizations"].get<int>(), r["time_per_realization_ms"].get<double>(), r["gflops"].get<double>(),
                  100 * r["peak_fraction"].get<double>(), 100 * r["executed_peak_fraction"].get<double>(),
                  r["max_error"].get<double>(), r["rms_error"].get<double>(),
                  r["worst_frequency"].get<std::string>().c_str(), r["periodogram_max_rel_error"].get<double>(),
                  r["periodogram_rms_rel_error"].get<double>(), r["variance_max_rel_error"].get<double>(),
                  r["variance_rms_rel_error"].get<double>());
    md += line;
  }
  // Each NUFFT row against exact32 direct on the same workload, measured in the same run.
  std::map<std::string, double> exact32;
  for (const auto& r : bench["benchmarks"])
    if (r["status"] == "ok" && r["mode"] == "exact32")
      exact32[r["workload"].get<std::string>()] = r["time_per_realization_ms"].get<double>();
  std::string nufftRows;
  for (const auto& r : bench["benchmarks"]) {
    if (r["status"] != "ok" || r.value("method", "direct") != "nufft") continue;
    const std::string w = r["workload"].get<std::string>();
    if (!exact32.count(w)) continue;
    const double ms = r["time_per_realization_ms"].get<double>();
    const nlohmann::json& st = r["stage_ms"];
    const double m = r["realizations"].get<double>();
    const auto stage = [&](const char* name) { return st.value(name, 0.0) / m; };
    std::snprintf(line, sizeof line, "| %s | %s | %s | %d | %d | %.2f | %.2f / %.2f / %.2f / %.2f | %.2f | %.2f× |\n",
                  w.c_str(), r["mode"].get<std::string>().c_str(), r.value("nufft_upsampling", "").c_str(),
                  r["nufft_width"].get<int>(), r["nufft_fine_grid"].get<int>(), ms, stage("spread"), stage("convert"),
                  stage("fft"), stage("deconvolve"), exact32[w], exact32[w] / ms);
    nufftRows += line;
  }
  if (!nufftRows.empty())
    md +=
        "\n## NUFFT against exact32 direct (same run; docs/nufft.md)\n\n| workload | mode | σ | kernel width | "
        "fine grid | ms / realization | spread / convert / fft / deconvolve ms | exact32 ms | exact32 / NUFFT "
        "|\n|---|---|---|---|---|---|---|---|---|\n" +
        nufftRows;
  if (bench.contains("cost_model")) md += costModelMarkdown(bench);
  const auto& sh = bench["sharding"];
  std::snprintf(line, sizeof line,
                "\n## Sharding overhead\n\n%s (N = %d, M = %d, exact32-acc64) as %d shards one after another on this "
                "device (submissions of %d realizations; the single run's: %d), merged on the host: %.1f ms + merge "
                "%.1f ms against %.1f ms in one run (overhead %+.1f %%; a shard's process start not counted).\n",
                sh["workload"].get<std::string>().c_str(), sh["n"].get<int>(), sh["realizations"].get<int>(),
                sh["shards"].get<int>(), sh["shard_batch"].get<int>(), sh["single_batch"].get<int>(),
                sh["sharded_wall_ms"].get<double>(), sh["merge_ms"].get<double>(), sh["single_wall_ms"].get<double>(),
                100 * sh["overhead"].get<double>());
  md += line;
  md +=
      "\n## Hard cases (docs/numerics.md, the numerical hard cases), largest error over all frequencies of the "
      "grid\n\n| mode "
      "| case | max error | "
      "tolerance | |\n|---|---|---|---|---|\n";
  for (const auto& h : bench["hard_cases"]) {
    std::snprintf(line, sizeof line, "| %s | %s | %.1e | %.0e | %s |\n", h["mode"].get<std::string>().c_str(),
                  h["case"].get<std::string>().c_str(), h["max_error"].get<double>(), h["tolerance"].get<double>(),
                  h["passed"].get<bool>() ? "pass" : "**FAIL**");
    md += line;
  }
  return md;
}

}  // namespace stochspec
