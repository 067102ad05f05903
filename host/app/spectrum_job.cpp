// Running a spectrum job: its parts on one or several devices, the shard or checkpoint state it writes, and the
// outputs every spectrum verb (and merge) writes.
#include <chrono>
#include <cstdio>
#include <exception>
#include <map>
#include <optional>
#include <thread>

#include "app/commands.h"
#include "app/options.h"
#include "app/progress.h"
#include "common/error.h"
#include "io/atomic_file.h"
#include "io/manifest.h"
#include "io/npy.h"
#include "io/points_file.h"
#include "io/spectrum_files.h"
#include "samplers/poisson.h"
#include "shard/state_file.h"
#include "spectrum/check.h"
#include "theory/jitter_theory.h"

namespace stochspec {
namespace {

const char* kNormalization =
    "S(w) = (1/N) sum_j exp(-2 pi i w.x_j); mean = <S>; amplitude = |<S>|; periodogram = N <|S|^2>; "
    "variance = N (V(Re S) + V(Im S)), unbiased (M - 1); pixel (x, y) <-> w = (x - K/2, y - K/2)";

// What must agree for shards and checkpoints to belong to one run (the batch does not change results).
nlohmann::json configJson(const SpectrumJob& job) {
  nlohmann::json config = job.points
                              ? nlohmann::json{{"input_crc32", job.input["crc32"]}, {"n", job.points->n}}
                              : nlohmann::json{{"sampler", job.run.spec.key}, {"n", job.run.n}, {"seed", job.run.seed}};
  config.update({{"k", job.options.k},
                 {"realizations", job.options.realizations},
                 {"precision", precisionName(job.options.precision)}});
  // Only where it is not the direct sum, so that earlier state files still match.
  if (job.options.method != Method::direct)
    config["method"] = methodName(job.options.method), config["tolerance"] = job.options.tolerance;
  if (job.options.method != Method::direct && job.options.upsampling != Upsampling::automatic)
    config["upsampling"] = upsamplingName(job.options.upsampling);
  return config;
}

}  // namespace

nlohmann::json methodJson(const SpectrumOptions& options, const SpectrumResult& result) {
  nlohmann::json j = {
      {"asked", methodName(options.method)}, {"used", methodName(result.method)}, {"why", result.methodWhy}};
  if (result.method == Method::nufft) {
    const NufftPlan& p = result.nufft;
    j["tolerance"] = p.tolerance;
    j["nufft"] = {{"kernel", "exp(beta (sqrt(1 - z^2) - 1)), piecewise polynomial"},
                  {"width", p.width},
                  {"beta", p.beta},
                  {"degree", p.degree},
                  {"fine_grid", p.fine},
                  {"upsampling", p.upsampling == Upsampling::fiveFourths ? 1.25 : 2.0},
                  {"upsampling_why", p.upsamplingWhy},
                  {"arithmetic_why", p.arithmeticWhy},
                  {"fixed_point_bits", p.scaleBits},
                  {"fft", p.fp64 ? "VkFFT fp64" : "VkFFT fp32"},
                  {"fine_grid_bands", p.fine / result.nufftLayout.bandRows},
                  {"column_segments", result.nufftLayout.segments}};
  }
  return j;
}

namespace {

std::string checkpointPath(const SpectrumJob& job) {
  return (job.outDir / checkpointName(job.stem, job.shard)).string();
}

// The state a checkpoint or shard file names its run by.
nlohmann::json stateManifest(const SpectrumJob& job, const char* kind, const RealizationRange& range) {
  return {{"kind", kind},
          {"tool", toolJson()},
          {"stem", job.stem},
          {"label", job.label},
          {"gallery", job.gallery},
          {"rings", ringBinningName(job.rings)},
          {"config", configJson(job)},
          {job.points ? "input" : "sampler", job.points ? job.input : samplerJson(job.run)},
          {"experiment", job.experiment},
          {"shard",
           {{"index", job.shard.index},
            {"count", job.shard.count},
            {"first", range.first},
            {"realizations", range.count}}}};
}

// The checkpoint to resume from, if --resume and it exists; refused when it belongs to another run.
std::optional<StateFile> loadCheckpoint(const SpectrumJob& job, const RealizationRange& range) {
  const std::string path = checkpointPath(job);
  if (!job.resume) return std::nullopt;
  if (!std::filesystem::exists(path)) {
    std::fprintf(stderr, "stochspec: %s: no checkpoint, starting from the first realization\n", path.c_str());
    return std::nullopt;
  }
  StateFile f = readStateFile(path);
  const nlohmann::json want = stateManifest(job, "checkpoint", range);
  for (const char* field : {"kind", "config", "shard"})
    if (f.manifest.value(field, nlohmann::json()) != want[field])
      throw Error(Exit::input, path + ": the checkpoint is of another run (" + field + " " +
                                   f.manifest.value(field, nlohmann::json()).dump() + ", this run " +
                                   want[field].dump() + ")");
  if (f.manifest["tool"]["commit"] != want["tool"]["commit"])
    throw Error(Exit::input, path + ": the checkpoint was written by commit " + f.manifest["tool"]["commit"].dump() +
                                 ", this is " + want["tool"]["commit"].dump());
  if (f.state.k != job.options.k || f.state.count >= range.count)
    throw Error(Exit::input, path + ": the checkpoint's state does not fit the run");
  std::fprintf(stderr, "stochspec: %s: resuming after %lld of %d realizations\n", path.c_str(),
               static_cast<long long>(f.state.count), range.count);
  return f;
}

void addGpuMs(std::map<std::string, double>& into, const std::map<std::string, double>& ms) {
  for (const auto& [stage, v] : ms) into[stage] += v;
}

}  // namespace

nlohmann::json samplerJson(const SamplerRun& run) {
  nlohmann::json j = {
      {"key", run.spec.key}, {"n", run.n}, {"seed", run.seed}, {"generated_on", run.spec.onGpu() ? "device" : "host"}};
  if (run.spec.family == Family::gjitter) j["sigma_fraction_of_spacing"] = run.spec.sigma;
  if (run.spec.family == Family::poisson) {
    j["relative_radius"] = run.spec.poissonRadius;
    j["min_distance"] = poissonMinDistance(run.n, run.spec.poissonRadius);
    j["method"] = "dart throwing on the torus, counter-based candidates";
  }
  return j;
}

std::string samplerComment(const SamplerRun& run, int realizations, int k) {
  return "sampler: " + run.spec.key + "  n: " + std::to_string(run.n) +
         "  realizations: " + std::to_string(realizations) + "  k: " + std::to_string(k) +
         "  seed: " + std::to_string(run.seed);
}

SpectrumOutputs samplerOutputs(const SpectrumJob& job, const SpectrumOptions& options) {
  SpectrumOutputs out;
  out.outDir = job.outDir;
  out.dumpPoints = job.dumpPoints;
  out.stem = job.stem;
  out.label = job.label;
  out.gallery = job.gallery;
  out.rings = job.rings;
  if (job.points) {
    out.originKey = "input";
    out.origin = job.input;
    out.originComment = inputComment(job.input, options.k);
    return out;
  }
  out.originKey = "sampler";
  out.origin = samplerJson(job.run);
  out.originComment = samplerComment(job.run, options.realizations, options.k);
  out.extraColumns = radialTheoryColumns(job.run.spec, job.run.n, options.k);
  return out;
}

nlohmann::json writeSpectrumOutputs(const std::vector<vk::DeviceInfo>& devices, bool timestamps,
                                    const SpectrumOutputs& out, const SpectrumOptions& options,
                                    const SpectrumResult& result, const CheckResult& check) {
  const double spectrumMs = result.spectrumMs();
  const int m = options.realizations;
  if (m < 2)
    std::fprintf(stderr,
                 "stochspec: warning: %s: M = 1, so the variance of the spectrum is undefined and written as NaN "
                 "(use -m 2 or more)\n",
                 out.stem.c_str());
  nlohmann::json fields = {{"label", out.label},
                           {out.originKey, out.origin},
                           {"config",
                            {{"k", options.k},
                             {"realizations", m},
                             {"batch", result.batch},
                             {"frequency_bands", result.bands},
                             {"precision", precisionName(options.precision)},
                             {"method", methodJson(options, result)},
                             {"rings", ringBinningName(out.rings)}}},
                           {"normalization", kNormalization},
                           {"timings",
                            {{"gpu_ms", result.gpuMs},
                             {"spectrum_ms", spectrumMs},
                             {"spectrum_ms_per_realization", spectrumMs / m},
                             {"wall_ms", result.wallMs},
                             {"source", timestamps ? "timestamps" : "unavailable"}}},
                           {"check", checkResultJson(check)},
                           {"outputs", {{"exr", out.stem + ".exr"}, {"radial_csv", out.stem + ".radial.csv"}}}};
  if (out.gallery)
    fields["outputs"].update({{"points", out.stem + ".points.txt"}, {"spectra_npy", out.stem + ".spectra.npy"}});
  fields.update(out.extra);
  nlohmann::json manifest = provenanceJson(devices.size() == 1 ? &devices[0] : nullptr, fields);
  std::string deviceNames;
  for (const auto& d : devices) deviceNames += (deviceNames.empty() ? "" : "; ") + deviceLine(d);
  const std::vector<std::string> comments = {
      toolLine(),
      "label: " + out.label,
      out.originComment,
      devices.empty() ? "devices: merged from shards, each named in the manifest" : "device: " + deviceNames,
      "command: " + commandLine(),
      "normalization: " + std::string(kNormalization),
      std::string("rings: ") + ringBinningComment(out.rings) +
          "; anisotropy_db = 10 log10(var/mean^2) of the periodogram (nan for ring 0, DC alone)"};
  writeSpectrumExr(out.outDir / (out.stem + ".exr"), result.stats);
  writeRadialCsv(out.outDir / (out.stem + ".radial.csv"), radialAverage(result.stats, out.rings), comments,
                 out.extraColumns);
  if (!out.dumpPoints.empty()) writeUtkText(out.dumpPoints, result.points);
  if (out.gallery) {
    PointSet first = result.points;
    first.realizations = 1;
    first.xy.resize(2 * std::size_t(first.n));
    writeUtkText(out.outDir / (out.stem + ".points.txt"), first);
    const auto& s = result.stats;
    std::vector<float> images;
    for (const auto* channel : {&s.periodogram, &s.amplitude, &s.variance})
      for (double v : *channel) images.push_back(float(v));
    writeNpyFloat32(out.outDir / (out.stem + ".spectra.npy"), images, {3, s.k, s.k});
  }
  writeJsonFile(out.outDir / (out.stem + ".json"), manifest);
  std::fprintf(stderr, "stochspec: %s: %.2f ms per realization on %s; check %s\n", out.stem.c_str(), spectrumMs / m,
               devices.empty() ? "the shards' devices" : deviceNames.c_str(), check.passed ? check.status() : "FAILED");
  return manifest;
}

nlohmann::json runSpectrumJob(const std::vector<vk::Context*>& devices, const SpectrumJob& job) {
  const int m = job.options.realizations;
  const RealizationRange range =
      job.shard.given ? partRange(m, job.shard.index, job.shard.count) : RealizationRange{0, m};
  const int parts = devices.size() > 1 ? int(devices.size()) : job.split;
  const std::optional<StateFile> checkpoint = parts == 1 ? loadCheckpoint(job, range) : std::nullopt;

  // Part p of the range, on device p (several devices) or one after another (one device).
  std::vector<SpectrumResult> results(static_cast<std::size_t>(parts));
  std::vector<SpectrumOptions> partOptions(std::size_t(parts), job.options);
  Progress progress(job.stem);
  for (int p = 0; p < parts; ++p) {
    const RealizationRange part = partRange(range.count, p, parts);
    SpectrumOptions& o = partOptions[std::size_t(p)];
    o.first = range.first + part.first;
    o.realizations = part.count;
    o.keepAllPoints = !job.dumpPoints.empty();
    if (parts == 1) {
      o.progress = [&progress](int done, int total) { progress.update(done, total); };
      if (checkpoint) o.resume = &checkpoint->state;
      if (job.checkpointSeconds > 0) {
        o.checkpointSeconds = job.checkpointSeconds;
        o.checkpoint = [&job, range](const Accumulator& state) {
          writeStateFile(checkpointPath(job), {stateManifest(job, "checkpoint", range), state}, true);
        };
      }
    }
  }
  auto compute = [&job](vk::Context& ctx, const SpectrumOptions& o) {
    return job.points ? computeSpectrumOfPoints(ctx, *job.points, o) : computeSpectrum(ctx, job.run, o);
  };
  const auto start = std::chrono::steady_clock::now();
  if (devices.size() > 1) {
    std::vector<std::exception_ptr> errors(devices.size());
    std::vector<std::thread> threads;
    for (std::size_t p = 0; p < devices.size(); ++p)
      threads.emplace_back([&, p] {
        try {
          results[p] = compute(*devices[p], partOptions[p]);
        } catch (...) {
          errors[p] = std::current_exception();
        }
      });
    for (auto& t : threads) t.join();
    for (const auto& e : errors)
      if (e) std::rethrow_exception(e);
  } else {
    for (int p = 0; p < parts; ++p) results[std::size_t(p)] = compute(*devices.front(), partOptions[std::size_t(p)]);
  }

  // The parts merged in order; one part is its own state, untouched.
  SpectrumResult whole;
  whole.state = {job.options.k, 0, std::vector<double>(4 * Accumulator::elements(job.options.k), 0.0)};
  whole.points = results.front().points;
  whole.pointsFirst = results.front().pointsFirst;
  whole.batch = results.front().batch;
  whole.method = results.front().method, whole.methodWhy = results.front().methodWhy;
  whole.nufft = results.front().nufft, whole.nufftLayout = results.front().nufftLayout;
  whole.bands = results.front().bands;
  nlohmann::json partsJson = nlohmann::json::array();
  std::vector<vk::DeviceInfo> infos;
  for (int p = 0; p < parts; ++p) {
    SpectrumResult& r = results[std::size_t(p)];
    mergeInto(whole.state, r.state);
    addGpuMs(whole.gpuMs, r.gpuMs);
    if (p > 0 && !job.dumpPoints.empty())
      whole.points.xy.insert(whole.points.xy.end(), r.points.xy.begin(), r.points.xy.end());
    if (p > 0 && !job.dumpPoints.empty()) whole.points.realizations += r.points.realizations;
    const vk::Context& ctx = *devices[std::size_t(p) % devices.size()];
    partsJson.push_back({{"device", deviceJson(ctx.info)},
                         {"first", partOptions[std::size_t(p)].first},
                         {"realizations", partOptions[std::size_t(p)].realizations}});
    if (p < int(devices.size())) infos.push_back(ctx.info);
  }
  whole.stats = finalizeAccumulator(whole.state, job.points ? job.points->n : job.run.n);
  whole.wallMs = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  SpectrumOptions rangeOptions = job.options;
  rangeOptions.first = range.first;
  rangeOptions.realizations = range.count;
  const CheckResult check =
      job.points ? checkAgainstPoints(*job.points, rangeOptions, whole) : checkAgainstCpu(job.run, rangeOptions, whole);
  bool timestamps = true;
  for (const vk::Context* c : devices) timestamps = timestamps && c->timestamps;

  nlohmann::json manifest;
  if (job.shard.given) {
    manifest = stateManifest(job, "shard", range);
    manifest["host"] = hostJson();
    manifest["command"] = commandLine();
    manifest["devices"] = partsJson;
    manifest["batch"] = whole.batch;
    manifest["method_used"] = methodName(whole.method);
    manifest["timings"] = {{"gpu_ms", whole.gpuMs}, {"spectrum_ms", whole.spectrumMs()}, {"wall_ms", whole.wallMs}};
    manifest["check"] = checkResultJson(check);
    const std::string path = (job.outDir / (shardStem(job.stem, job.shard) + ".state")).string();
    writeStateFile(path, {manifest, whole.state});
    std::fprintf(stderr, "stochspec: %s: realizations [%d, %d) of %d; check %s\n", path.c_str(), range.first,
                 range.first + range.count, m, check.passed ? check.status() : "FAILED");
  } else {
    SpectrumOutputs out = samplerOutputs(job, job.options);
    out.extra = {{"devices", partsJson}, {"layout", {{"parts", parts}}}};
    manifest = writeSpectrumOutputs(infos, timestamps, out, job.options, whole, check);
    if (job.keepState)
      writeStateFile(job.outDir / (job.stem + ".state"), {stateManifest(job, "run", range), whole.state});
  }
  std::error_code ec;
  std::filesystem::remove(checkpointPath(job), ec);  // the run is whole: nothing to resume
  return manifest;
}

std::vector<CLI::Option*> addShardOptions(CLI::App* cmd, const std::shared_ptr<ShardOptions>& options) {
  return {
      cmd->add_option("--shard", options->shard,
                      "Compute only shard i of n (i/n, 0-based) and write its state for `stochspec merge`"),
      cmd->add_option("--split", options->split,
                      "Accumulate in this many parts merged in order, bitwise as many shards merged would")
          ->check(inBound(kShardsBound))
          ->capture_default_str(),
      cmd->add_flag("--resume", options->resume, "Continue from the checkpoint in the output folder, if there is one"),
      cmd->add_option("--checkpoint-seconds", options->checkpointSeconds,
                      "Seconds between checkpoints of the accumulator state (0: none)")
          ->check(CLI::Range(0.0, 1e9))
          ->capture_default_str(),
      cmd->add_flag("--keep-state", options->keepState, "Also write <stem>.state, the run's accumulator state (fp64)")};
}

void applyShardOptions(const ShardOptions& options, const GlobalOptions& global, SpectrumJob& job) {
  const int m = job.options.realizations;
  if (!options.shard.empty()) job.shard = parseShard(options.shard, "--shard");
  if (job.shard.count > m)
    throw Error(Exit::usage, "--shard: " + std::to_string(job.shard.count) + " shards of M = " + std::to_string(m) +
                                 " realizations would leave some empty");
  const RealizationRange range =
      job.shard.given ? partRange(m, job.shard.index, job.shard.count) : RealizationRange{0, m};
  const bool severalDevices = global.device == "all" || global.device.find(',') != std::string::npos;
  if (severalDevices && options.split != 1)
    throw Error(Exit::usage, "--split: several devices split the realizations one part per device already");
  if (options.split > range.count)
    throw Error(Exit::usage, "--split: " + std::to_string(options.split) + " parts of " + std::to_string(range.count) +
                                 " realizations would leave some empty");
  if (options.resume && (severalDevices || options.split != 1))
    throw Error(Exit::usage, "--resume: only a run on one device in one part checkpoints (use --shard to split)");
  if (job.shard.given && !job.dumpPoints.empty())
    throw Error(Exit::usage, "--dump-points: not with --shard (merge writes the outputs; points come from `points`)");
  if (options.resume && !job.dumpPoints.empty())
    throw Error(Exit::usage, "--dump-points: not with --resume (the points before the checkpoint are not kept)");
  job.split = int(options.split);
  job.resume = options.resume;
  job.checkpointSeconds = options.checkpointSeconds;
  job.keepState = options.keepState;
}

}  // namespace stochspec
