// `stochspec render`: the analytic-scene renderer. With a scene file (experiments/scenes/*.toml) it renders one
// image (or, with --explain, says what it would simulate and how it would sample); with a sheet experiment
// (experiments/fig7.toml, fig8.toml, fig9.toml) it renders the paper's comparison sheets: strategies × spp,
// error against render time, and what each effect costs on this device.
#include <toml++/toml.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <optional>

#include "app/commands.h"
#include "app/options.h"
#include "app/plot_script.h"
#include "app/progress.h"
#include "common/error.h"
#include "io/atomic_file.h"
#include "io/experiment.h"
#include "io/file_kind.h"
#include "io/manifest.h"
#include "io/npy.h"
#include "io/toml_fields.h"
#include "render/cpu_render.h"
#include "render/gpu_render.h"
#include "render/render_files.h"
#include "render/render_shards.h"
#include "render/sheet.h"
#include "shard/render_checkpoint.h"

namespace stochspec {

namespace {

namespace fs = std::filesystem;

// The same scene with the same effects, rendered once at high spp (in `parts` parts; `from` and `checkpoint` as
// renderInParts') and cached under <out>/reference/.
ReferenceImage referenceImage(GpuRenderer& renderer, const Scene& scene, const RenderRequest& r, int spp,
                              const fs::path& out, int parts = 1, const RenderResume* from = nullptr,
                              const RenderCheckpointFn& checkpoint = {}) {
  ReferenceImage ref;
  ref.spp = spp;
  ref.file = referencePath(out, scene, r, spp, parts);
  if (std::optional<Image> cached = readCachedReference(ref.file, scene)) {
    ref.image = std::move(*cached);
    ref.cached = true;
    return ref;
  }
  const RenderSetup setup = makeSetup(scene, referenceRequest(r, spp));
  std::fprintf(stderr, "stochspec: rendering the %d spp reference of %s (cached as %s)\n", spp, scene.name.c_str(),
               ref.file.string().c_str());
  ref.image = renderInParts(renderer, setup, {0, spp}, parts, from, checkpoint).image;
  // Every MSE rests on it: the reference is checked against the twin too (a 4×4 lattice of pixels).
  if (!compareWithTwin(setup, ref.image, 4).passed())
    throw Error(Exit::checkFailed, "the reference image disagrees with its CPU twin");
  ensureWritableDir(ref.file.parent_path());
  writeImageExr(ref.file, ref.image);
  commitOutputs();  // a cache, valid whatever becomes of this run (nothing else is written yet)
  return ref;
}

struct RenderResult {
  GpuRender gpu;
  TwinComparison check;
  double mse = -1;
};

// Renders a scene, checks the twin, compares with the reference (unless null) and writes <stem>.exr, .png, .json.
// `from` and `checkpoint`: a checkpoint to continue from and the hook that writes one (one part only).
RenderResult renderJob(vk::Context& ctx, GpuRenderer& renderer, const Scene& scene, const RenderRequest& r,
                       const ReferenceImage* ref, const fs::path& out, const std::string& stem, int parts,
                       const RenderResume* from, const RenderCheckpointFn& checkpoint) {
  const RenderSetup setup = makeSetup(scene, r);
  RenderResult res;
  res.gpu = renderInParts(renderer, setup, {0, r.spp}, parts, from, checkpoint);
  res.check = compareWithTwin(setup, res.gpu.image, 8);
  const Image& img = res.gpu.image;
  nlohmann::json reference = nullptr;
  if (ref) {
    res.mse = meanSquaredError(img, ref->image);
    reference = {
        {"strategy", kReferenceStrategy}, {"spp", ref->spp}, {"file", ref->file.string()}, {"cached", ref->cached}};
  }
  writeRenderImages(out, stem, img, false);
  nlohmann::json fields = renderFields(setup, r);
  if (parts > 1) fields["layout"] = {{"parts", parts}};
  writeJsonFile(out / (stem + ".json"), renderManifest(&ctx.info, fields, res.gpu.milliseconds,
                                                       ctx.timestamps ? "device timestamps" : "unavailable", reference,
                                                       ref ? nlohmann::json(res.mse) : nlohmann::json(nullptr),
                                                       checkJson(res.check, "CPU twin (fp64), 8x8 pixels"), stem));
  return res;
}

// When a checkpoint is due: `seconds` (--checkpoint-seconds; 0: never) since start() or the last one.
class CheckpointClock {
 public:
  explicit CheckpointClock(double seconds) : seconds_(seconds) {}
  bool on() const { return seconds_ > 0; }
  void start() { last_ = std::chrono::steady_clock::now(); }
  bool due() {
    const auto now = std::chrono::steady_clock::now();
    if (!on() || std::chrono::duration<double>(now - last_).count() < seconds_) return false;
    last_ = now;
    return true;
  }

 private:
  double seconds_;
  std::chrono::steady_clock::time_point last_ = std::chrono::steady_clock::now();
};

// A scene's render settings from the command line; `run` uses the defaults.
struct SceneSettings {
  RenderRequest request;
  std::vector<std::string> effects, domains;
  int referenceSpp = 1024;
  bool explainOnly = false, noReference = false;
  std::string shard;  // --shard i/n
  long long split = 1;
  bool resume = false;
  double checkpointSeconds = 5;
};

// A render's checkpoint (render/render_shards.h), of a plain render or a shard in one part: read with --resume
// before any device work (and before the reference is rendered), written after a submission whenever
// --checkpoint-seconds have passed, removed once the render is whole.
class RenderCheckpoint {
 public:
  RenderCheckpoint(const std::string& stem, const nlohmann::json& config, const ShardSpec& shard,
                   RealizationRange range, const SceneSettings& settings, const fs::path& outDir)
      : manifest_(renderRunManifest("checkpoint", stem, config, shard, range)),
        path_(outDir / checkpointName(stem, shard)),
        clock_(settings.split == 1 ? settings.checkpointSeconds : 0) {
    if (!settings.resume) return;
    if (!fs::exists(path_)) {
      std::fprintf(stderr, "stochspec: %s: no checkpoint, starting from the first estimate\n", path_.c_str());
      return;
    }
    resumed_ = readRenderCheckpoint(path_, manifest_);
    std::fprintf(stderr, "stochspec: %s: resuming after rows [0, %d) whole and %d estimates of the band after\n",
                 path_.c_str(), resumed_->at.rows, resumed_->at.estimates);
  }
  const RenderResume* resumed() const { return resumed_ ? &*resumed_ : nullptr; }
  // The hook for the render about to start (none with --checkpoint-seconds 0 or several parts).
  RenderCheckpointFn hook() {
    if (!clock_.on()) return {};
    clock_.start();
    return [this](const PixelStats& soFar, RenderProgress at, double milliseconds) {
      if (clock_.due()) writeRenderCheckpoint(path_, manifest_, soFar, at, milliseconds);
    };
  }
  void remove() const {
    std::error_code ec;
    fs::remove(path_, ec);  // the render is whole: nothing to resume
  }

 private:
  nlohmann::json manifest_;
  fs::path path_;
  CheckpointClock clock_;
  std::optional<RenderResume> resumed_;
};

// ---- comparison sheets ----

// A sheet's checkpoint (shard/render_checkpoint.h), of a plain sheet or a sheet shard in one part: the parts it
// renders are the reference's estimates then every render's (the sheet's order). Read with --resume before any
// device work; written when --checkpoint-seconds have passed, after a submission of the part in progress (as a
// render's, RenderCheckpoint) or once a part is complete; removed once the sheet's parts are. A plain sheet's
// reference is not held: it is in its cache as soon as it is rendered.
class SheetCheckpoint {
 public:
  SheetCheckpoint(const Sheet& sheet, const Scene& scene, const ShardSpec& shard, const ShardOptions& sharding,
                  const fs::path& outDir)
      : manifest_(renderRunManifest("checkpoint", sheet.name, sheetConfig(sheet, scene), shard,
                                    partRange(sheet.referenceSpp, shard.index, shard.count))),
        path_(outDir / checkpointName(sheet.name, shard)),
        held_(shard.given ? 0 : 1),
        width_(scene.camera.width),
        height_(scene.camera.height),
        clock_(sharding.split == 1 ? sharding.checkpointSeconds : 0) {
    estimates_.push_back(partRange(sheet.referenceSpp, shard.index, shard.count).count);
    for (int spp : sheet.spps)
      for (std::size_t k = 0; k < sheet.strategies.size(); ++k)
        estimates_.push_back(partRange(spp, shard.index, shard.count).count);
    if (!sharding.resume) return;
    if (!fs::exists(path_)) {
      std::fprintf(stderr, "stochspec: %s: no checkpoint, starting from the first estimate\n", path_.c_str());
      return;
    }
    resumed_ = readSheetCheckpoint(path_, manifest_, estimates_, held_);
    done_ = resumed_->done;
    std::fprintf(stderr,
                 "stochspec: %s: resuming after %d of %zu parts (the reference, then the renders) complete, rows [0, "
                 "%d) whole and %d estimates of the band after\n",
                 path_.c_str(), done_.parts, estimates_.size(), resumed_->current.at.rows,
                 resumed_->current.at.estimates);
  }
  // Part `part` as the checkpoint holds it complete, if it does.
  std::optional<GpuRender> completed(int part) const {
    if (!resumed_ || part < held_ || part >= resumed_->done.parts) return std::nullopt;
    const std::size_t size = PixelStats::valuesFor(width_, height_), at = std::size_t(part - held_) * size;
    GpuRender g;
    g.stats = {width_, height_, estimates_[std::size_t(part)],
               std::vector<double>(resumed_->done.values.begin() + std::ptrdiff_t(at),
                                   resumed_->done.values.begin() + std::ptrdiff_t(at + size))};
    g.image = g.stats.image();
    g.milliseconds = resumed_->done.milliseconds[std::size_t(part - held_)];
    return g;
  }
  // Where part `part` resumes from, if the checkpoint has it in progress.
  const RenderResume* resumed(int part) const {
    return resumed_ && resumed_->done.parts == part ? &resumed_->current : nullptr;
  }
  // The hook for the part in progress (none with --checkpoint-seconds 0 or several parts).
  RenderCheckpointFn hook() {
    if (!clock_.on()) return {};
    return [this](const PixelStats& soFar, RenderProgress at, double milliseconds) {
      if (clock_.due()) writeSheetCheckpoint(path_, manifest_, done_, soFar, at, milliseconds);
    };
  }
  // Part `part` is complete (`g`, null for a part not held): held from now on, and a checkpoint when one is due and
  // parts remain.
  void complete(int part, const GpuRender* g) {
    if (!clock_.on() || part < done_.parts) return;  // held already
    if (part >= held_) {
      done_.values.insert(done_.values.end(), g->stats.values.begin(), g->stats.values.end());
      done_.milliseconds.push_back(g->milliseconds);
    }
    done_.parts = part + 1;
    if (std::size_t(done_.parts) < estimates_.size() && clock_.due()) {
      const PixelStats next{width_, height_, estimates_[std::size_t(done_.parts)],
                            std::vector<double>(PixelStats::valuesFor(width_, height_), 0.0)};
      writeSheetCheckpoint(path_, manifest_, done_, next, {0, 0}, 0);
    }
  }
  void remove() const {
    std::error_code ec;
    fs::remove(path_, ec);  // the sheet's parts are complete: nothing to resume
  }

 private:
  nlohmann::json manifest_;
  fs::path path_;
  int held_, width_, height_;
  CheckpointClock clock_;
  std::vector<int> estimates_;  // of every part
  std::optional<SheetResume> resumed_;
  SheetDone done_;
};

// What each effect the scene has costs: the cost strategy's render at the sheet's largest spp (its estimates of
// `range`), against the same with that effect compiled out.
std::vector<EffectCost> effectCosts(GpuRenderer& renderer, const Sheet& sheet, const Scene& scene,
                                    RealizationRange range) {
  RenderRequest c;
  c.seed = sheet.seed, c.strategy = sheet.costStrategy, c.spp = sheet.spps.back();
  // One render's time varies by tens of ms on a shared CPU device: each side is the fastest of three.
  auto fastest = [&](const RenderRequest& r) {
    const RenderSetup setup = makeSetup(scene, r);
    double best = renderer.render(setup, range).milliseconds;
    for (int i = 0; i < 2; ++i) best = std::min(best, renderer.render(setup, range).milliseconds);
    return best;
  };
  std::vector<EffectCost> costs;
  const double all = fastest(c);
  const Effects effects = deriveEffects(scene);
  for (int i = 0; i < kEffects; ++i) {
    if (!effects.state[i].on) continue;
    RenderRequest off = c;
    off.forced[Effect(i)] = false;
    costs.push_back({effectName(Effect(i)), all, fastest(off)});
  }
  return costs;
}

// The sheet's renders (spp by spp, the strategies in each), each in `parts` parts, with the reference rendered in
// as many (its cache keyed by them), then what each effect costs.
int runSheet(vk::Context& ctx, const Sheet& sheet, const Scene& scene, const fs::path& outRoot, int parts,
             SheetCheckpoint& checkpoint) {
  const fs::path out = outRoot / deviceSlug(ctx.info.name) / sheet.name;
  ensureWritableDir(out / "renders");
  RenderRequest base;
  base.seed = sheet.seed;
  GpuRenderer renderer(ctx);
  // Every render of the sheet has the scene's own effects, so one reference serves them all.
  const ReferenceImage ref = referenceImage(renderer, scene, base, sheet.referenceSpp, out / "renders", parts,
                                            checkpoint.resumed(0), checkpoint.hook());
  checkpoint.complete(0, nullptr);
  Progress progress(sheet.name);
  std::vector<SheetRender> renders;
  const int total = int(sheet.spps.size() * sheet.strategies.size());
  for (int spp : sheet.spps)
    for (const std::string& key : sheet.strategies) {
      progress.update(int(renders.size()), total);
      const RenderRequest r{key, spp, {}, {}, sheet.seed};
      const RenderSetup setup = makeSetup(scene, r);
      const int part = int(renders.size()) + 1;
      const std::optional<GpuRender> held = checkpoint.completed(part);
      const GpuRender g =
          held ? *held : renderInParts(renderer, setup, {0, spp}, parts, checkpoint.resumed(part), checkpoint.hook());
      checkpoint.complete(part, &g);
      renders.push_back({g.image, g.milliseconds, compareWithTwin(setup, g.image, 8), renderFields(setup, r)});
    }
  const std::vector<EffectCost> costs = effectCosts(renderer, sheet, scene, {0, sheet.spps.back()});
  const bool passed = writeSheet(out, &ctx.info, deviceLine(ctx.info), sheet, scene, ref, renders, costs,
                                 ctx.timestamps ? "device timestamps" : "unavailable", parts);
  checkpoint.remove();
  if (!sheet.plot.empty()) runPlotScript(sheet.plot, {(out / "summary.json").string()});
  return passed ? 0 : int(Exit::checkFailed);
}

// Shard i of n of a sheet: of every render and of the reference, estimates [⌊i·spp/n⌋, ⌊(i+1)·spp/n⌋) in `parts`
// parts, each checked against the twin's same estimates; what each effect costs on its estimates of the largest
// spp; all written to <sheet>.shard-i-of-n.state (payload welford-sheet) for `stochspec merge`.
int runSheetShard(vk::Context& ctx, const Sheet& sheet, const Scene& scene, const ShardSpec& shard, int parts,
                  SheetCheckpoint& checkpoint, const fs::path& outDir) {
  const auto start = std::chrono::steady_clock::now();
  GpuRenderer renderer(ctx);
  RenderRequest base;
  base.seed = sheet.seed;
  std::vector<double> values, renderMs;  // the states and device times of the reference, then of each render
  bool passed = true;
  auto part = [&](const RenderRequest& r, int lattice) {
    const RenderSetup setup = makeSetup(scene, r);
    const RealizationRange range = partRange(r.spp, shard.index, shard.count);
    const int index = int(renderMs.size());
    const std::optional<GpuRender> held = checkpoint.completed(index);
    const GpuRender g =
        held ? *held : renderInParts(renderer, setup, range, parts, checkpoint.resumed(index), checkpoint.hook());
    checkpoint.complete(index, &g);
    const TwinComparison check = compareWithTwin(setup, g.image, lattice, range);
    passed = passed && check.passed();
    values.insert(values.end(), g.stats.values.begin(), g.stats.values.end());
    renderMs.push_back(g.milliseconds);
    return nlohmann::json{{"strategy", r.strategy},
                          {"spp", r.spp},
                          {"first", range.first},
                          {"realizations", range.count},
                          {"check", checkJson(check, "CPU twin (fp64), this shard's estimates")}};
  };
  const nlohmann::json reference = part(referenceRequest(base, sheet.referenceSpp), 4);
  nlohmann::json renders = nlohmann::json::array();
  Progress progress(sheet.name);
  const int total = int(sheet.spps.size() * sheet.strategies.size());
  for (int spp : sheet.spps)
    for (const std::string& key : sheet.strategies) {
      progress.update(int(renders.size()), total);
      renders.push_back(part({key, spp, {}, {}, sheet.seed}, 8));
    }
  const RealizationRange costRange = partRange(sheet.spps.back(), shard.index, shard.count);
  nlohmann::json costs = nlohmann::json::array();
  for (const EffectCost& e : effectCosts(renderer, sheet, scene, costRange))
    costs.push_back({{"effect", e.effect}, {"ms_with", e.msWith}, {"ms_without", e.msWithout}});
  double totalMs = 0;
  for (double ms : renderMs) totalMs += ms;
  const double wallMs = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  writeSheetShard(
      outDir, sheet.name,
      {shard, partRange(sheet.referenceSpp, shard.index, shard.count), sheetConfig(sheet, scene),
       provenanceJson(&ctx.info, {{"reference", reference},
                                  {"renders", renders},
                                  {"check", {{"passed", passed}}},
                                  {"timings",
                                   {{"render_ms", totalMs},
                                    {"wall_ms", wallMs},
                                    {"reference_ms", renderMs.front()},
                                    {"renders_ms", std::vector<double>(renderMs.begin() + 1, renderMs.end())},
                                    {"effect_costs", costs}}},
                                  {"devices", {{{"device", deviceJson(ctx.info)}}}},
                                  {"layout", {{"parts", parts}}}})},
      values);
  checkpoint.remove();
  std::printf("%s: shard %d of %d, %zu renders and the reference, %.2f ms%s\n",
              (outDir / (shardStem(sheet.name, shard) + ".state")).c_str(), shard.index, shard.count, renders.size(),
              totalMs, passed ? "" : " (CPU twin check FAILED)");
  return passed ? 0 : int(Exit::checkFailed);
}

// Shard i of n renders estimates [⌊i·spp/n⌋, ⌊(i+1)·spp/n⌋) of every pixel, in --split parts, checks them against
// the twin's same estimates and writes their state for `stochspec merge` (render/render_shards.h).
int renderShard(vk::Context& ctx, const Scene& scene, const RenderRequest& r, const SceneSettings& settings,
                const ShardSpec& shard, RenderCheckpoint& checkpoint, const fs::path& outDir) {
  const RenderSetup setup = makeSetup(scene, r);
  const RealizationRange range = partRange(r.spp, shard.index, shard.count);
  GpuRenderer renderer(ctx);
  const auto start = std::chrono::steady_clock::now();
  const GpuRender g =
      renderInParts(renderer, setup, range, int(settings.split), checkpoint.resumed(), checkpoint.hook());
  const TwinComparison check = compareWithTwin(setup, g.image, 8, range);
  const double wallMs = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  nlohmann::json fields = renderFields(setup, r);
  fields.update(
      {{"check", checkJson(check, "CPU twin (fp64), 8x8 pixels, this shard's estimates")},
       {"timings", {{"render_ms", g.milliseconds}, {"wall_ms", wallMs}}},
       {"devices", {{{"device", deviceJson(ctx.info)}, {"first", range.first}, {"realizations", range.count}}}},
       {"layout", {{"parts", settings.split}}}});
  const std::string stem = renderStem(scene, r);
  writeRenderShard(outDir, stem,
                   {shard, range, renderConfig(scene, r, settings.noReference ? 0 : settings.referenceSpp),
                    provenanceJson(&ctx.info, fields)},
                   g.stats);
  checkpoint.remove();
  std::printf("%s: estimates [%d, %d) of %d, %.2f ms%s\n", (outDir / (shardStem(stem, shard) + ".state")).c_str(),
              range.first, range.first + range.count, r.spp, g.milliseconds,
              check.passed() ? "" : " (CPU twin check FAILED)");
  return check.passed() ? 0 : int(Exit::checkFailed);
}

int renderScene(const GlobalOptions& global, const FileOptions& options, const SceneSettings& settings) {
  if (!options.plotScript.empty()) throw Error(Exit::usage, "--plot-script needs a sheet file (a scene has no plot)");
  const Scene scene = loadScene(options.file);
  RenderRequest r = settings.request;
  for (const std::string& e : settings.effects) {
    const auto eq = e.find('=');
    const std::string value = eq == std::string::npos ? "" : e.substr(eq + 1);
    if (value != "on" && value != "off") throw Error(Exit::usage, "--effect takes NAME=on|off, not '" + e + "'");
    if (!r.forced.emplace(parseEffect(e.substr(0, eq)), value == "on").second)
      throw Error(Exit::usage, "--effect " + e.substr(0, eq) + " is given twice");
  }
  for (const std::string& d : settings.domains) {
    const auto eq = d.find('=');
    if (eq == std::string::npos) throw Error(Exit::usage, "--domain takes NAME=KEY, not '" + d + "'");
    if (!r.domainStrategies.emplace(d.substr(0, eq), d.substr(eq + 1)).second)
      throw Error(Exit::usage, "--domain " + d.substr(0, eq) + " is given twice");
  }
  const RenderSetup setup = makeSetup(scene, r);
  const ShardSpec shard = settings.shard.empty() ? ShardSpec{} : parseShard(settings.shard, "--shard");
  const RealizationRange range = partRange(r.spp, shard.index, shard.count);
  if (shard.count > r.spp)
    throw Error(Exit::usage, "--shard: " + std::to_string(shard.count) + " shards of " + std::to_string(r.spp) +
                                 " estimates per pixel would leave some empty");
  if (settings.split < 1 || settings.split > range.count)
    throw Error(Exit::usage, "--split " + std::to_string(settings.split) + ": needs 1 to " +
                                 std::to_string(range.count) + " parts (the estimates per pixel it renders)");
  if (settings.resume && settings.split != 1)
    throw Error(Exit::usage, "--resume: only a render in one part checkpoints (use --shard to split)");
  if (settings.explainOnly) {
    std::fputs(explain(setup.effects, setup.domains).c_str(), stdout);
    return 0;
  }
  const fs::path outDir = options.out.empty() ? fs::path(outputRoot()) / "render" : fs::path(options.out);
  ensureWritableDir(outDir);
  const std::string stem = renderStem(scene, r);
  RenderCheckpoint checkpoint(stem, renderConfig(scene, r, settings.noReference ? 0 : settings.referenceSpp), shard,
                              range, settings, outDir);
  return withContext(global, [&](vk::Context& ctx) {
    if (shard.given) return renderShard(ctx, scene, r, settings, shard, checkpoint, outDir);
    GpuRenderer renderer(ctx);
    std::optional<ReferenceImage> ref;
    if (!settings.noReference) ref = referenceImage(renderer, scene, r, settings.referenceSpp, outDir);
    const RenderResult res = renderJob(ctx, renderer, scene, r, ref ? &*ref : nullptr, outDir, stem,
                                       int(settings.split), checkpoint.resumed(), checkpoint.hook());
    checkpoint.remove();
    std::printf("%s: %.2f ms", (outDir / (stem + ".exr")).c_str(), res.gpu.milliseconds);
    if (res.mse >= 0) std::printf(", MSE %.3e against %d spp", res.mse, settings.referenceSpp);
    std::printf("%s\n", res.check.passed() ? "" : " (CPU twin check FAILED)");
    return res.check.passed() ? 0 : int(Exit::checkFailed);
  });
}

}  // namespace

int runSheetFile(const GlobalOptions& global, const FileOptions& options, const ShardOptions& sharding) {
  const toml::table root = parseExperimentFile(options.file, "scene");
  Sheet sheet = loadSheet(options.file, root);
  if (!options.plotScript.empty()) sheet.plot = options.plotScript;
  if (options.noPlot) sheet.plot.clear();
  const Scene scene = loadScene(sheet.scene.string());
  for (const std::string& key : sheet.strategies)
    for (int spp : sheet.spps) makeSetup(scene, {key, spp, {}, {}, sheet.seed});
  const ShardSpec shard = sharding.shard.empty() ? ShardSpec{} : parseShard(sharding.shard, "--shard");
  // Every render (and the reference) splits its estimates: the fewest bound the shards and the parts.
  const int fewest = std::min(*std::min_element(sheet.spps.begin(), sheet.spps.end()), sheet.referenceSpp);
  if (shard.count > fewest)
    throw Error(Exit::usage, "--shard: " + std::to_string(shard.count) + " shards of " + options.file +
                                 "'s renders would leave some empty (its fewest estimates per pixel: " +
                                 std::to_string(fewest) + ")");
  const int least = partRange(fewest, shard.index, shard.count).count;
  if (sharding.split < 1 || sharding.split > least)
    throw Error(Exit::usage, "--split " + std::to_string(sharding.split) + ": needs 1 to " + std::to_string(least) +
                                 " parts (the estimates per pixel of " + options.file + "'s smallest render" +
                                 (shard.given ? " in this shard)" : ")"));
  if (sharding.resume && sharding.split != 1)
    throw Error(Exit::usage, "--resume: only a render sheet in one part checkpoints (use --shard to split)");
  const fs::path outDir = options.out.empty() ? fs::path(outputRoot()) / "render" : fs::path(options.out);
  ensureWritableDir(outDir);
  SheetCheckpoint checkpoint(sheet, scene, shard, sharding, outDir);
  return withContext(global, [&](vk::Context& ctx) {
    return shard.given ? runSheetShard(ctx, sheet, scene, shard, int(sharding.split), checkpoint, outDir)
                       : runSheet(ctx, sheet, scene, outDir, int(sharding.split), checkpoint);
  });
}

int runSceneFile(const GlobalOptions& global, const FileOptions& options, const ShardOptions& shard) {
  SceneSettings settings;
  settings.shard = shard.shard, settings.split = shard.split;
  settings.resume = shard.resume, settings.checkpointSeconds = shard.checkpointSeconds;
  return renderScene(global, options, settings);
}

Command addRenderCommand(CLI::App& app, const GlobalOptions& global) {
  CLI::App* cmd = app.add_subcommand(
      "render", "Render an analytic scene, simulating only the effects it calls for (Fig 7-9 with a sheet file)");
  auto options = std::make_shared<FileOptions>();
  auto settings = std::make_shared<SceneSettings>();
  cmd->add_option("file", options->file,
                  "Scene (experiments/scenes/*.toml) or sheet experiment (experiments/fig7.toml)")
      ->required()
      ->check(nonEmptyPath("the scene file"));
  // What a scene takes from the command line; a sheet sets all of it in its [sheet] table.
  const std::vector<CLI::Option*> sceneOnly = {
      cmd->add_option("-s,--sampler", settings->request.strategy, "Sampler key driving every domain")
          ->capture_default_str(),
      cmd->add_option("--spp", settings->request.spp, "Estimates per pixel")
          ->check(inBound(kSppBound))
          ->capture_default_str(),
      cmd->add_option("--domain", settings->domains, "Per-domain strategy, NAME=KEY (pixel, lens, light, time)"),
      cmd->add_option("--effect", settings->effects,
                      "Force an effect, NAME=on|off (antialiasing, defocus, soft-shadows, motion-blur)"),
      cmd->add_option("--seed", settings->request.seed, "Seed of the sample sets")
          ->check(inBound(kSeedBound))
          ->capture_default_str(),
      cmd->add_option("--reference-spp", settings->referenceSpp, "Samples per pixel of the cached reference")
          ->check(inBound(kSppBound))
          ->capture_default_str(),
      cmd->add_flag("--no-reference", settings->noReference, "Skip the reference image and the MSE"),
      cmd->add_flag("--explain", settings->explainOnly, "Print the effects and sampling domains, render nothing")};
  cmd->add_flag("--no-plot", options->noPlot, "Skip a sheet's plot script");
  addOutOption(cmd, std::shared_ptr<std::string>(options, &options->out),
               "Output folder (default " + outputRoot() + "/render)");
  addPlotScriptOption(cmd, std::shared_ptr<std::string>(options, &options->plotScript));
  cmd->add_option("--shard", settings->shard,
                  "Render only shard i of n (i/n, 0-based) of each pixel's estimates (of every render of a sheet) and "
                  "write its state for `stochspec merge`");
  cmd->add_option("--split", settings->split,
                  "Accumulate in this many parts merged in order, bitwise as many shards merged would")
      ->check(inBound(kShardsBound))
      ->capture_default_str();
  cmd->add_flag("--resume", settings->resume,
                "Continue from the render's (or sheet's) checkpoint in the output folder, if there is one");
  cmd->add_option("--checkpoint-seconds", settings->checkpointSeconds,
                  "Seconds between checkpoints of the per-pixel state (0: none)")
      ->check(CLI::Range(0.0, 1e9))
      ->capture_default_str();
  return [=, &global] {
    const toml::table root = parseExperimentFile(options->file, "scene");
    requireVerb(options->file, root, "render");
    if (!isSheet(root)) return renderScene(global, *options, *settings);
    for (const CLI::Option* o : sceneOnly)
      if (o->count() > 0)
        throw Error(Exit::usage, o->get_name() + " does not apply to a render sheet (" + options->file +
                                     " sets its strategies, spps, seed and reference in [sheet]); it applies to a "
                                     "scene, e.g. the sheet's scene file");
    ShardOptions sharding;
    sharding.shard = settings->shard, sharding.split = settings->split, sharding.resume = settings->resume;
    sharding.checkpointSeconds = settings->checkpointSeconds;
    return runSheetFile(global, *options, sharding);
  };
}

}  // namespace stochspec
