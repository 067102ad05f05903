#include "view/viewer.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <memory>
#include <numeric>
#include <optional>
#include <sstream>

#include "app/commands.h"
#include "common/error.h"
#include "common/scope_exit.h"
#include "io/atomic_file.h"
#include "io/experiment.h"
#include "io/png_file.h"
#include "io/spectrum_files.h"
#include "samplers/gpu_samplers.h"
#include "view/image_worker.h"
#include "view/present.h"
#include "view_shared.h"
#include "vk/program.h"

namespace stochspec::view {

const char* const kKeyHelp =
    "Keys:\n"
    "  1 2 3 4   show the periodogram N<|S|^2>, |<S>|, N V(S), or realization 0's points (tab: next)\n"
    "  space     pause or resume the accumulation        r   reset (start again from M = 0)\n"
    "  ] [       next or previous strategy                = -  N times or divided by 4\n"
    "  . ,       sigma + or - 0.05 (gjitter, bjitter, ugjitter)\n"
    "  o         radial average overlay on or off        s   save (what `spectrum` writes, plus a PNG)\n"
    "  h         this help in the window                 q   quit (also escape)\n"
    "Strategy, N and sigma changes restart the accumulation. With FILE.exr... the keys 1-3, ] [ (next or previous\n"
    "file), o, s (the PNG only), h and q work.";

namespace {

using Clock = std::chrono::steady_clock;

struct Statistic {
  const char* name;   // in the PNG's name
  const char* label;  // what the HUD says it is
};
// What a frame that accumulates aims at: 40 ms leaves one realization's overrun of room under the 50 ms the window
// promises (docs/view.md).
constexpr double kFrameSeconds = 0.040;

constexpr Statistic kStatistics[] = {{"periodogram", "PERIODOGRAM N<|S|^2>"},
                                     {"amplitude", "AMPLITUDE |<S>|"},
                                     {"variance", "VARIANCE N V(S)"},
                                     {"points", "POINTS OF REALIZATION 0"}};

// The strategies ] and [ step through; σ-taking ones get the current σ.
const char* const kStrategies[] = {"random",     "jitter", "gjitter",    "bjitter", "ugjitter", "rotgrid",
                                   "sobol.owen", "halton", "hammersley", "lhs",     "poisson"};

std::string familyOf(const std::string& key) { return key.substr(0, key.find(':')); }

std::string number(double v) {
  char s[32];
  std::snprintf(s, sizeof s, "%.4g", v);
  return s;
}

// The key for `family` with the current σ (and β of ugjitter).
std::string keyFor(const std::string& family, const SamplerSpec& current, double sigma) {
  if (family == "gjitter" || family == "bjitter") return family + ":" + number(sigma);
  if (family == "ugjitter")
    return "ugjitter:" + number(current.family == Family::ugjitter ? current.beta : 1.0) + "," + number(sigma);
  if (family == familyOf(current.key)) return current.key;
  return family;
}

// A timed event of --script: "wait SECONDS", "done" (until M realizations), "key NAME", "resize W H", "iconify",
// "restore".
struct ScriptLine {
  std::string verb, arg;
  int w = 0, h = 0;
  double seconds = 0;
  int line = 0;
};

int keyCode(const std::string& name) {
  if (name == "space") return GLFW_KEY_SPACE;
  if (name == "tab") return GLFW_KEY_TAB;
  if (name == "escape") return GLFW_KEY_ESCAPE;
  if (name.size() != 1) return -1;
  const char c = name[0];
  if (c >= 'a' && c <= 'z') return GLFW_KEY_A + (c - 'a');
  if (c >= '0' && c <= '9') return GLFW_KEY_0 + (c - '0');
  switch (c) {
    case '[':
      return GLFW_KEY_LEFT_BRACKET;
    case ']':
      return GLFW_KEY_RIGHT_BRACKET;
    case '=':
      return GLFW_KEY_EQUAL;
    case '-':
      return GLFW_KEY_MINUS;
    case '.':
      return GLFW_KEY_PERIOD;
    case ',':
      return GLFW_KEY_COMMA;
    default:
      return -1;
  }
}

std::vector<ScriptLine> readScript(const std::filesystem::path& path) {
  std::ifstream in(path);
  if (!in) throw Error(Exit::input, "cannot read the script " + path.string());
  std::vector<ScriptLine> lines;
  std::string text;
  for (int number = 1; std::getline(in, text); ++number) {
    if (const auto hash = text.find('#'); hash != std::string::npos) text.resize(hash);
    std::istringstream words(text);
    ScriptLine l;
    l.line = number;
    if (!(words >> l.verb)) continue;
    bool ok = true;
    if (l.verb == "wait")
      ok = bool(words >> l.seconds) && l.seconds >= 0;
    else if (l.verb == "key")
      ok = bool(words >> l.arg) && keyCode(l.arg) >= 0;
    else if (l.verb == "resize")
      ok = bool(words >> l.w >> l.h) && l.w > 0 && l.h > 0;
    else
      ok = l.verb == "done" || l.verb == "iconify" || l.verb == "restore";
    std::string rest;
    if (!ok || words >> rest)
      throw Error(
          Exit::input, path.string(), number,
          "expected `wait SECONDS`, `done`, `key NAME`, `resize W H`, `iconify` or `restore`, got '" + text + "'");
    lines.push_back(l);
  }
  return lines;
}

// One cell per character of the HUD grid (view_shared.h's font: ASCII).
struct TextGrid {
  int cols = 0, rows = 0;
  std::vector<std::uint32_t> cells;
  void resize(int c, int r) { cols = c, rows = r, cells.assign(std::size_t(c) * std::size_t(r), 0); }
  void put(int col, int row, const std::string& s) {
    for (char ch : s) {
      if (row < 0 || row >= rows || col < 0 || col >= cols) return;
      const unsigned c = static_cast<unsigned char>(ch);
      cells[std::size_t(row) * std::size_t(cols) + std::size_t(col++)] = c >= 32 && c <= 127 ? c : '?';
    }
  }
};

struct Viewer {
  vk::Context& ctx;
  ViewOptions o;
  Window window;
  // The display passes (shaders/view/display.comp), in drawing order.
  vk::Program imagePass, ringsPass, legendPass, textPass;
  vk::Buffer image, rings, text, pixels, screenshot, tables;
  TextGrid hud;
  std::unique_ptr<SpectrumAccumulator> acc;
  SpectrumStats shown;             // the saved spectrum shown (files)
  std::optional<PointSet> points;  // realization 0's, for the points image (live)
  ImageWorker worker;              // makes the image buffer's contents
  std::uint64_t generation = 0;    // of the run, file or statistic: images of earlier ones are dropped
  int imageK = 0, ringCount = 0;   // what the image and rings buffers hold
  std::uint32_t imageShow = 0;     // and which statistic (o.show, once the worker has caught up)
  bool paused = false, help = false, radial = true, dirty = true, wantSave = false, saved = false;
  bool redraw = true;                         // the whole window is out of date, not just the HUD band
  bool iconified = false;                     // minimised: nothing is drawn, accumulation goes on
  bool heavy = false;                         // this frame read the state back or redraws the whole window
  std::uint32_t textCells = 0, hudCells = 0;  // cells that hold a character: all of them, those in the HUD band
  int file = 0;
  double perRealization = 0;  // seconds, smoothed over the realizations added
  double rate = 0, sigma = 0.25, frameMs = 0;
  // What a frame costs after accumulation (draw, present), smoothed: frames that only redraw the HUD, and those
  // that redraw the whole window or read the state back.
  double drawSeconds = 0, heavySeconds = 0;
  std::string status;
  std::vector<ScriptLine> script;
  std::size_t scriptAt = 0;
  std::optional<bool> awaitIconified;  // the state the script's last iconify or restore waits for
  Clock::time_point scriptWait = Clock::now(), uploaded;

  Viewer(vk::Context& c, const ViewOptions& options) : ctx(c), o(options) {
    if (o.run.spec.family == Family::gjitter || o.run.spec.family == Family::bjitter ||
        o.run.spec.family == Family::ugjitter)
      sigma = o.run.spec.sigma;
    if (!o.script.empty()) script = readScript(o.script);
    for (const ScriptLine& l : script)
      if (l.verb == "done" && o.target == 0 && o.files.empty())
        throw Error(Exit::usage, o.script.string(), l.line, "`done` waits for -m realizations: give -m");
  }

  bool live() const { return o.files.empty(); }

  void restart() {
    acc.reset();
    if (o.run.spec.gridBased() && gridSide(o.run.n) == 0) {
      const int side = int(std::lround(std::sqrt(double(o.run.n))));
      o.run.n = side * side;
    }
    SpectrumOptions options = o.spectrum;
    // The batch cap a headless `spectrum -m M` uses, so that a save writes its manifest's batch too.
    options.realizations = o.target > 0 ? o.target : 64;
    acc = std::make_unique<SpectrumAccumulator>(ctx, o.run, options);
    points.reset();
    perRealization = 0, rate = 0, dirty = true, ++generation;
  }

  void loadFile() {
    shown = readSpectrumExr(o.files[std::size_t(file)]);
    dirty = true, ++generation;
  }

  void changeStrategy(const std::string& key) {
    SamplerSpec spec = parseSamplerKey(key);
    SamplerRun run = o.run;
    run.spec = spec;
    if (spec.gridBased() && gridSide(run.n) == 0) {
      const int side = int(std::lround(std::sqrt(double(run.n))));
      run.n = side * side;
    }
    validatePointCount(spec, run.n);
    o.run = run;
    restart();
  }

  void onKey(int key) {
    redraw = true;
    const bool isLive = live();
    if (key >= GLFW_KEY_1 && key <= GLFW_KEY_4 && (isLive || key != GLFW_KEY_4))
      o.show = std::uint32_t(key - GLFW_KEY_1), dirty = true, ++generation;
    if (key == GLFW_KEY_TAB) o.show = (o.show + 1) % (isLive ? 4u : 3u), dirty = true, ++generation;
    if (key == GLFW_KEY_O) radial = !radial;
    if (key == GLFW_KEY_H) help = !help;
    if (key == GLFW_KEY_S) wantSave = true;
    if (key == GLFW_KEY_Q || key == GLFW_KEY_ESCAPE) glfwSetWindowShouldClose(window.glfw, GLFW_TRUE);
    try {
      if (!isLive) {
        const int files = int(o.files.size());
        if (key == GLFW_KEY_RIGHT_BRACKET || key == GLFW_KEY_LEFT_BRACKET) {
          file = (file + (key == GLFW_KEY_RIGHT_BRACKET ? 1 : files - 1)) % files;
          loadFile();
        }
        return;
      }
      if (key == GLFW_KEY_SPACE) paused = !paused;
      if (key == GLFW_KEY_R) restart();
      if (key == GLFW_KEY_RIGHT_BRACKET || key == GLFW_KEY_LEFT_BRACKET) {
        const int count = int(std::size(kStrategies));
        const std::string family = familyOf(o.run.spec.key);
        int at = 0;
        while (at < count && family != kStrategies[at]) ++at;
        at = (at == count ? 0 : at + (key == GLFW_KEY_RIGHT_BRACKET ? 1 : count - 1)) % count;
        changeStrategy(keyFor(kStrategies[at], o.run.spec, sigma));
      }
      if (key == GLFW_KEY_EQUAL || key == GLFW_KEY_MINUS) {
        const long long n = key == GLFW_KEY_EQUAL ? 4ll * o.run.n : o.run.n / 4;
        validatePointCount(o.run.spec, n);
        o.run.n = int(n);
        restart();
      }
      const bool takesSigma = o.run.spec.family == Family::gjitter || o.run.spec.family == Family::bjitter ||
                              o.run.spec.family == Family::ugjitter;
      if ((key == GLFW_KEY_PERIOD || key == GLFW_KEY_COMMA) && takesSigma) {
        const double next = std::max(0.0, sigma + (key == GLFW_KEY_PERIOD ? 0.05 : -0.05));
        changeStrategy(keyFor(familyOf(o.run.spec.key), o.run.spec, next));
        sigma = next;
      }
    } catch (const Error& e) {
      // A change the strategy cannot take (e.g. N out of range) is refused and said; the run goes on.
      status = e.what();
    }
  }

  // Plays the script's lines that are due. A save waits for the next frame's pixels, so the script waits for it;
  // a resize waits a frame for the window's answer, iconify and restore until the window manager has answered
  // (at most 5 s: without a window manager, as under a bare Xvfb, nothing happens).
  void playScript() {
    while (scriptAt < script.size() && !wantSave) {
      if (awaitIconified) {
        if (*awaitIconified != iconified && Clock::now() < scriptWait) return;
        awaitIconified.reset(), scriptWait = Clock::now();
      }
      const ScriptLine& l = script[scriptAt];
      if (Clock::now() < scriptWait) return;
      if (l.verb == "done" && (acc && acc->done() < o.target)) return;
      ++scriptAt;
      if (l.verb == "wait")
        scriptWait =
            Clock::now() + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(l.seconds));
      if (l.verb == "key") onKey(keyCode(l.arg));
      if (l.verb == "resize") glfwSetWindowSize(window.glfw, l.w, l.h);
      if (l.verb == "iconify") glfwIconifyWindow(window.glfw);
      if (l.verb == "restore") glfwRestoreWindow(window.glfw);
      if (l.verb == "iconify" || l.verb == "restore")
        awaitIconified = l.verb == "iconify", scriptWait = Clock::now() + std::chrono::seconds(5);
      if (l.verb == "resize" || l.verb == "iconify" || l.verb == "restore") return;
    }
  }

  bool accumulating() const { return live() && !paused && (o.target == 0 || acc->done() < o.target); }

  // Whether a readback is due: at most four a second while accumulating, and the final state always.
  bool readbackDue() {
    return dirty && !worker.busy() && (!accumulating() || Clock::now() - uploaded > std::chrono::milliseconds(250));
  }

  // Adds realizations one submission each while the frame's own clock leaves room for one more and for the rest of
  // the frame (drawing and present, smoothed), so that a slow realization costs only its own overrun, not that of
  // a whole slice sized in advance. A frame that only redraws the HUD adds at least one; one that reads back or
  // redraws everything adds none when none fits.
  void accumulate(Clock::time_point frameStart) {
    const double rest = heavy ? heavySeconds : drawSeconds;
    for (int added = 0; accumulating(); ++added) {
      const double elapsed = std::chrono::duration<double>(Clock::now() - frameStart).count();
      const bool fits = perRealization > 0 ? elapsed + perRealization + rest <= kFrameSeconds : added == 0;
      if (!fits && (added > 0 || heavy)) return;
      const auto start = Clock::now();
      acc->add(1);
      const double seconds = std::chrono::duration<double>(Clock::now() - start).count();
      rate = rate == 0 ? 1 / seconds : 0.8 * rate + 0.2 / seconds;
      // Up at once, down slowly: on a shared machine one fast realization does not make the next frame too long.
      perRealization = std::max(seconds, 0.7 * perRealization + 0.3 * seconds);
      dirty = true;
    }
  }

  // Hands what the image shows to the worker: the state read back (the device's part), or the file's statistics,
  // or realization 0's points (sampled once per run).
  void startImage() {
    ImageJob job;
    job.show = o.show, job.generation = generation, job.k = o.spectrum.k;
    if (!live())
      job.stats = shown;
    else if (o.show == gpu::kShowPoints)
      job.points = points ? *points : *(points = samplePoints(ctx, o.run, 1));
    else
      job.state = acc->state(), job.n = o.run.n;
    worker.start(std::move(job));
    dirty = false;
    uploaded = Clock::now();
  }

  // Copies a finished image into the buffers the display passes read (no frame is in flight between frames).
  void showImage(const Image& made) {
    if (made.generation != generation) return;  // of a run or file since replaced, which set `dirty`
    const std::size_t k = std::size_t(made.k);
    if (image.size != k * k * sizeof(std::uint32_t)) {
      if (image.buffer) vk::destroyBuffer(ctx, image), vk::destroyBuffer(ctx, rings);
      image = vk::createBuffer(ctx, k * k * sizeof(std::uint32_t), vk::Memory::host);
      rings = vk::createBuffer(ctx, k * sizeof(float), vk::Memory::host);
    }
    std::copy(made.colours.begin(), made.colours.end(), static_cast<std::uint32_t*>(image.mapped));
    std::copy(made.rings.begin(), made.rings.end(), static_cast<float*>(rings.mapped));
    imageK = made.k, ringCount = int(made.rings.size()), imageShow = made.show;
    redraw = true;
  }

  // Waits until the image shows the current state (the first frame, and a save's screenshot).
  void finishImage() {
    while (dirty || worker.busy()) {
      if (!worker.busy()) startImage();
      showImage(worker.wait());
    }
  }

  void resizeTargets() {
    const std::size_t bytes = std::size_t(window.extent.width) * window.extent.height * 4;
    if (pixels.size == bytes) return;
    vkDeviceWaitIdle(ctx.device);
    if (pixels.buffer) vk::destroyBuffer(ctx, pixels), vk::destroyBuffer(ctx, screenshot), vk::destroyBuffer(ctx, text);
    pixels = vk::createBuffer(ctx, bytes, vk::Memory::device);
    redraw = true;
    screenshot = vk::createBuffer(ctx, bytes, vk::Memory::host);
    hud.resize(int(window.extent.width) / gpu::kCellW + 1, int(window.extent.height) / gpu::kCellH + 1);
    text = vk::createBuffer(ctx, 2 * hud.cells.size() * 4, vk::Memory::host);  // the cells, then the list
  }

  // The spectrum method that runs: --method, or what auto chose for this N and K (the accumulator's choice).
  std::string methodShown() const {
    const Method used = chooseMethod(o.spectrum, o.run.n).method;
    return std::string(methodName(used)) + (o.spectrum.method == Method::automatic ? " (AUTO)" : "");
  }

  void writeHud() {
    hud.resize(hud.cols, hud.rows);
    const Statistic& st = kStatistics[o.show];
    const int side = gpu::imageSide(int(window.extent.width), int(window.extent.height));
    if (live()) {
      hud.put(0, 0,
              std::string(st.label) + "   " + o.run.spec.key + "   N " + std::to_string(o.run.n) + "   K " +
                  std::to_string(o.spectrum.k) + "   SEED " + std::to_string(o.run.seed));
      hud.put(0, 1,
              "M " + std::to_string(acc->done()) + (o.target > 0 ? " OF " + std::to_string(o.target) : "") + "   " +
                  number(rate) + " REALIZATIONS/S   " + number(frameMs) + " MS/FRAME   " +
                  precisionName(o.spectrum.precision) + "   " + methodShown() + "   " + ctx.info.name +
                  (paused ? "   PAUSED" : ""));
    } else {
      hud.put(0, 0, std::string(st.label) + "   " + o.files[std::size_t(file)].filename().string());
      hud.put(0, 1,
              "M " + std::to_string(shown.realizations) + "   N " + std::to_string(shown.n) + "   K " +
                  std::to_string(shown.k) + "   FILE " + std::to_string(file + 1) + " OF " +
                  std::to_string(o.files.size()));
    }
    hud.put(0, 2, status.empty() ? "H: HELP" : status);
    // Legend labels: one per decade, beside the bar.
    const int col = (gpu::legendX0(side) + gpu::kLegendBar + gpu::kCellW) / gpu::kCellW;
    const float lo = gpu::kShowLo[o.show], hi = gpu::kShowHi[o.show];
    for (int d = int(lo); d <= int(hi) && side > 1; ++d) {
      const float t = (float(d) - lo) / (hi - lo);
      const int y = gpu::imageY0() + int(std::lround(float(1 - t) * float(side - 1)));
      hud.put(col, std::min(y / gpu::kCellH, (gpu::imageY0() + side - 1) / gpu::kCellH),
              o.show == gpu::kShowPoints ? std::to_string(d + 1) : "1E" + std::to_string(d));
    }
    if (help) {
      std::istringstream lines(kKeyHelp);
      std::string line;
      for (int row = gpu::imageY0() / gpu::kCellH + 1; std::getline(lines, line); ++row) hud.put(2, row, line);
    }
    // The cells, then the indices of those that hold a character, in order: the HUD band's come first.
    auto* cells = static_cast<std::uint32_t*>(text.mapped);
    std::copy(hud.cells.begin(), hud.cells.end(), cells);
    textCells = hudCells = 0;
    for (std::size_t i = 0; i < hud.cells.size(); ++i) {
      if (hud.cells[i] == 0) continue;
      cells[hud.cells.size() + textCells++] = std::uint32_t(i);
      if (i < std::size_t(gpu::kHudRows * hud.cols)) ++hudCells;
    }
  }

  void save() {
    wantSave = false;
    saved = true;
    if ((live() && acc->done() == 0) || (!live() && iconified)) {
      status = live() ? "NOTHING TO SAVE: M = 0" : "NOTHING TO SAVE: THE WINDOW IS MINIMISED";
      return;
    }
    try {
      saveFiles();
    } catch (const Error& e) {
      status = e.what();
      std::fprintf(stderr, "stochspec: %s\n", e.what());
    }
  }

  // What `spectrum` writes for the same settings and M (live), and the window as a PNG (unless minimised).
  void saveFiles() {
    const std::string stem = live() ? stemForKey(o.run.spec.key) : o.files[std::size_t(file)].stem().string();
    OutputSet outputs;
    ensureWritableDir(o.outDir);
    if (live()) {
      SpectrumJob job;
      job.run = o.run;
      job.options = o.spectrum;
      job.options.realizations = acc->done();
      job.outDir = o.outDir;
      job.stem = stem;
      job.label = o.run.spec.key;
      SpectrumResult result = acc->result();
      CheckResult check = checkAgainstCpu(job.run, job.options, result);
      writeSpectrumOutputs({ctx.info}, ctx.timestamps, samplerOutputs(job, job.options), job.options, result, check);
    }
    if (iconified) {  // no window to capture
      commitOutputs();
      status = "SAVED " + (o.outDir / stem).string() + ", NO PNG WHILE MINIMISED";
      std::fprintf(stderr, "stochspec: saved %s (no PNG while minimised)\n", (o.outDir / stem).c_str());
      return;
    }
    const auto* px = static_cast<const std::uint8_t*>(screenshot.mapped);
    const int w = int(window.extent.width), h = int(window.extent.height);
    std::vector<std::uint8_t> rgb(std::size_t(w) * std::size_t(h) * 3);
    for (std::size_t i = 0; i < std::size_t(w) * std::size_t(h); ++i)
      for (std::size_t c = 0; c < 3; ++c) rgb[3 * i + c] = px[4 * i + (window.bgra ? 2 - c : c)];
    const std::filesystem::path png = o.outDir / (stem + "." + kStatistics[o.show].name + ".png");
    writePngBytes(png, w, h, rgb);
    commitOutputs();
    status = "SAVED " + png.string();
    std::fprintf(stderr, "stochspec: saved %s\n", png.c_str());
  }

  // Records the frame's passes. Between uploads only the HUD's numbers change, so only its band is redrawn: a full
  // frame costs tens of milliseconds of CPU on lavapipe, the band well under one (docs/view.md).
  void draw(VkCommandBuffer cmd, const gpu::ViewPush& push) {
    const std::initializer_list<const vk::Buffer*> buffers{&image, &rings, &text, &pixels, &tables};
    const std::uint32_t width = push.width, background = 0xff181818u;  // grey 24, opaque: the same in BGRA
    const std::uint32_t bandRows = std::min(push.height, std::uint32_t(gpu::kHudRows * gpu::kCellH));
    vkCmdFillBuffer(cmd, pixels.buffer, 0, redraw ? VK_WHOLE_SIZE : VkDeviceSize(width) * bandRows * 4, background);
    vk::computeBarrier(cmd);
    const std::uint32_t side = std::uint32_t(gpu::imageSide(int(width), int(push.height)));
    if (redraw && side > 1) {
      vk::dispatch(ctx, cmd, imagePass, buffers, &push, (side + 7) / 8, (side + 7) / 8);
      vk::dispatch(ctx, cmd, legendPass, buffers, &push, (gpu::kLegendBar + 7) / 8, (side + 7) / 8);
      vk::computeBarrier(cmd);
      if (radial && push.rings > 1) {
        vk::dispatch(ctx, cmd, ringsPass, buffers, &push, (side + 63) / 64);
        vk::computeBarrier(cmd);
      }
    }
    if (const std::uint32_t cells = redraw ? textCells : hudCells; cells > 0)
      vk::dispatch(ctx, cmd, textPass, buffers, &push, cells);
  }

  // The frame's work besides accumulation, decided first so that accumulating leaves room for it: a finished image to
  // show (the whole window is redrawn), or else a readback to hand to the worker.
  void prepare() {
    heavy = false;
    if (iconified) return;
    const bool readback = readbackDue();  // only while the worker has no image waiting
    if (readback)
      startImage();
    else if (std::optional<Image> made = worker.take())
      showImage(*made);
    heavy = readback || redraw;
  }

  // Draws and presents a frame; false when nothing was shown (minimised).
  bool frame() {
    if (iconified) {
      if (wantSave) save();  // the files; there is no window to capture
      return false;
    }
    if (!window.swapchain || window.resized) {
      if (!recreateSwapchain(ctx, window)) return false;  // framebuffer size 0: how some systems minimise
    }
    resizeTargets();
    if (!image.buffer || wantSave) finishImage();  // the first frame; a save's screenshot shows what it saves
    writeHud();
    gpu::ViewPush push{window.extent.width,
                       window.extent.height,
                       std::uint32_t(imageK),
                       std::uint32_t(ringCount),
                       gpu::kShowLo[imageShow],
                       gpu::kShowHi[imageShow],
                       (window.bgra ? gpu::kViewBgra : 0u) | (radial ? gpu::kViewRadial : 0u),
                       std::uint32_t(hud.cols),
                       std::uint32_t(hud.rows)};
    const bool saving = wantSave;
    const bool shownFrame =
        present(ctx, window, pixels, saving ? &screenshot : nullptr, [&](VkCommandBuffer cmd) { draw(cmd, push); });
    if (shownFrame) redraw = false;
    if (saving && shownFrame) save();
    return shownFrame;
  }

  void run() {
    if (live())
      restart();
    else
      loadFile();
    std::vector<double> times;  // ms, of the frames that count for the budget
    bool first = true, counted = false;
    for (auto last = Clock::now(); !glfwWindowShouldClose(window.glfw);) {
      const auto now = Clock::now();
      const double ms = std::chrono::duration<double, std::milli>(now - last).count();
      if (counted) frameMs = frameMs == 0 ? ms : 0.9 * frameMs + 0.1 * ms, times.push_back(ms);
      last = now;
      glfwPollEvents();
      playScript();
      const bool running = accumulating();
      prepare();
      accumulate(now);
      const auto drawn = Clock::now();
      saved = false;
      const bool presented = frame();
      const double seconds = std::chrono::duration<double>(Clock::now() - drawn).count();
      // A save's frame (the CPU check, the files) is not what the window costs per frame.
      if (!saved) {
        double& cost = heavy ? heavySeconds : drawSeconds;
        cost = cost == 0 ? seconds : 0.8 * cost + 0.2 * seconds;
      }
      // The budget is for the frames that accumulate: not the first, a save's, or one while minimised.
      counted = presented && running && !saved && !first;
      first = first && !presented;
      // Idle (paused, done, or showing files): draw again on input, or at 20 Hz for the script's clock.
      if (!accumulating() && !worker.busy()) glfwWaitEventsTimeout(0.05);
    }
    // What the window cost, for the record (docs/view.md).
    if (!times.empty()) {
      const double mean = std::accumulate(times.begin(), times.end(), 0.0) / double(times.size());
      const double worst = *std::max_element(times.begin(), times.end());
      auto p95 = times.begin() + std::ptrdiff_t(times.size() * 95 / 100);
      std::nth_element(times.begin(), p95, times.end());
      std::fprintf(stderr,
                   "stochspec: view: %zu frames accumulating, %.1f ms per frame on average, 95%% under %.1f ms, %.1f "
                   "ms at most, on %s\n",
                   times.size(), mean, *p95, worst, ctx.info.name.c_str());
    }
  }

  ~Viewer() {
    if (ctx.device) vkDeviceWaitIdle(ctx.device);
    acc.reset();
    for (vk::Buffer* b : {&image, &rings, &text, &pixels, &screenshot, &tables})
      if (b->buffer) vk::destroyBuffer(ctx, *b);
    for (vk::Program* pass : {&imagePass, &ringsPass, &legendPass, &textPass})
      if (pass->pipeline) vk::destroyProgram(ctx, *pass);
    destroyWindow(ctx, window);
  }
};

}  // namespace

int runViewer(const vk::ContextOptions& contextOptions, const ViewOptions& options) {
  const char* display = std::getenv("DISPLAY");
  if (!display || !*display)
    throw Error(Exit::noDevice,
                "view needs a display: DISPLAY is unset (on a headless machine: xvfb-run -a stochspec view ...)");
  if (!glfwInit()) throw Error(Exit::noDevice, std::string("cannot open the display DISPLAY=") + display);
  ScopeExit terminate([] { glfwTerminate(); });
  if (!glfwVulkanSupported()) throw Error(Exit::noDevice, "GLFW finds no Vulkan loader that can present to a window");
  std::uint32_t count = 0;
  const char** required = glfwGetRequiredInstanceExtensions(&count);
  vk::ContextOptions co = contextOptions;
  co.instanceExtensions.assign(required, required + count);
  co.deviceExtensions.push_back(VK_KHR_SWAPCHAIN_EXTENSION_NAME);
  vk::Context ctx;
  vk::createContext(ctx, co);
  ScopeExit destroy([&ctx] { vk::destroyContext(ctx); });
  {
    Viewer viewer(ctx, options);
    createWindow(ctx, viewer.window, options.width, options.height, "stochspec view");
    glfwSetWindowUserPointer(viewer.window.glfw, &viewer);
    glfwSetKeyCallback(viewer.window.glfw, [](GLFWwindow* g, int key, int, int action, int) {
      if (action == GLFW_PRESS) static_cast<Viewer*>(glfwGetWindowUserPointer(g))->onKey(key);
    });
    glfwSetFramebufferSizeCallback(viewer.window.glfw, [](GLFWwindow* g, int, int) {
      static_cast<Viewer*>(glfwGetWindowUserPointer(g))->window.resized = true;
    });
    // Minimised: no frames until restored, then a new swapchain (the old one's window was unmapped).
    glfwSetWindowIconifyCallback(viewer.window.glfw, [](GLFWwindow* g, int iconified) {
      Viewer& v = *static_cast<Viewer*>(glfwGetWindowUserPointer(g));
      v.iconified = iconified == GLFW_TRUE;
      if (!v.iconified) v.window.resized = v.redraw = true;
    });
    viewer.imagePass = vk::createProgram(ctx, "display_image", 5, sizeof(gpu::ViewPush), {});
    viewer.ringsPass = vk::createProgram(ctx, "display_rings", 5, sizeof(gpu::ViewPush), {});
    viewer.legendPass = vk::createProgram(ctx, "display_legend", 5, sizeof(gpu::ViewPush), {});
    viewer.textPass = vk::createProgram(ctx, "display_text", 5, sizeof(gpu::ViewPush), {});
    viewer.tables = vk::createBuffer(ctx, sizeof gpu::kViridis + sizeof gpu::kFont, vk::Memory::host);
    std::memcpy(viewer.tables.mapped, gpu::kViridis, sizeof gpu::kViridis);
    std::memcpy(static_cast<char*>(viewer.tables.mapped) + sizeof gpu::kViridis, gpu::kFont, sizeof gpu::kFont);
    viewer.run();
  }
  if (ctx.validationMessages > 0)
    throw Error(Exit::internal, std::to_string(ctx.validationMessages.load()) + " Vulkan validation message(s)");
  return 0;
}

}  // namespace stochspec::view
