#include "spectrum/gpu_spectrum.h"

#include <algorithm>
#include <chrono>
#include <cstring>
#include <memory>

#include "common/error.h"
#include "common/scope_exit.h"
#include "samplers/gpu_samplers.h"
#include "shared.h"
#include "spectrum/nufft_gpu.h"
#include "vk/buffer.h"
#include "vk/program.h"
#include "vk/timer.h"

namespace stochspec {
namespace {

// A CPU device's NUFFT batch: at most this many bytes of its largest fine grid (4 realizations at K = 512).
constexpr std::uint64_t kCpuNufftBatchBytes = 32ull << 20;

using vk::Buffer;
using vk::Memory;

struct Stage {
  vk::Program phasors, outerProduct, accumulate;
};

// Writes the points of realizations [first, first + count) into the host-visible points buffer, or records
// the commands that do.
using FillPoints = std::function<void(VkCommandBuffer, std::uint32_t first, std::uint32_t count, const Buffer&)>;

// What a precision mode compiles to: shader variants and element sizes.
struct ModeShaders {
  const char *phasors, *outerProduct, *accumulate;
  std::uint64_t tableElement, spectrumElement, stateElement;  // bytes
  // Outer-product tile columns (rows: kOpRows). fp64 takes 4: its carried sums are twice as wide, and without
  // AVX-512 (16 vector registers, not 32) llvmpipe's 4 × 8 tile ran 1.4 times slower than 4 × 4, which is as
  // fast with it (docs/performance.md).
  std::uint32_t tileCols;
};

ModeShaders shadersFor(Precision p) {
  switch (p) {
    case Precision::naive32:
      return {"phasors_naive32", "outer_product_s32", "accumulate_s32", 8, 8, 16, gpu::kOpCols};
    case Precision::exact32:
      return {"phasors_exact32", "outer_product_s32", "accumulate_s32", 8, 8, 16, gpu::kOpCols};
    case Precision::exact32acc64:
      return {"phasors_exact32", "outer_product_s64", "accumulate_s64", 8, 16, 32, gpu::kOpCols};
    default:
      return {"phasors_fp64", "outer_product_fp64", "accumulate_s64", 16, 16, 32, gpu::kOpAlign};
  }
}

std::uint32_t ceilDiv(std::uint32_t a, std::uint32_t b) { return (a + b - 1) / b; }

// Workgroup counts over 65 535 (the count Vulkan guarantees per dimension) go over two dimensions, balanced so
// that fewer than one row of groups idles; the shaders number the groups back consecutively.
struct Groups {
  std::uint32_t x, y;
};
Groups splitGroups(std::uint32_t groups) {
  const std::uint32_t rows = ceilDiv(groups, 65535);
  return {ceilDiv(groups, rows), rows};
}

}  // namespace

// Everything one accumulation holds on the device between add() calls.
struct SpectrumAccumulator::Impl {
  vk::Context& ctx;
  SpectrumOptions options;
  FillPoints fill;
  std::function<void()> release;  // of the points' source (the sampler stage)
  std::chrono::steady_clock::time_point start = std::chrono::steady_clock::now();
  ModeShaders mode;
  std::uint32_t k, n, half, rows, cols, width, lanes, tileCols, chunk, batch;
  std::uint32_t bandRows, bands;  // the grid's rows [b·bandRows, …) are computed as band b, each with its state
  Stage st;
  Buffer points, tableX, tableY, spectrum, readback;
  std::vector<Buffer> states;
  Method method = Method::direct;
  std::string methodWhy;
  NufftPlan plan;
  std::unique_ptr<NufftSpectrum> nufft;
  std::unique_ptr<vk::GpuTimer> timer;
  PointSet kept;
  int done = 0, resumed = 0;  // realizations in the state; how many of them came from a checkpoint

  static std::uint32_t wholeBlocks(std::uint32_t samples) { return ceilDiv(samples, gpu::kOpBlock) * gpu::kOpBlock; }

  Impl(vk::Context& c, int pointCount, const SpectrumOptions& o, FillPoints f,
       const std::function<void(VkCommandBuffer, const Buffer&)>& warmUp, std::function<void()> r)
      : ctx(c), options(o), fill(std::move(f)), release(std::move(r)) {
    ScopeExit undo([&] { destroy(); });
    if (needsFloat64(options.precision) && !ctx.info.float64)
      throw Error(Exit::noDevice, std::string("device lacks shaderFloat64, needed by --precision ") +
                                      precisionName(options.precision) + " (exact32 works without it)");
    mode = shadersFor(options.precision);
    k = std::uint32_t(options.k), n = std::uint32_t(pointCount);
    const MethodChoice choice = chooseMethod(options, pointCount);
    method = choice.method, methodWhy = choice.why;
    if (method == Method::nufft) {
      if (options.precision == Precision::naive32)
        throw Error(Exit::usage, "--method nufft has no naive32 variant (use exact32, exact32-acc64 or fp64)");
      const CostModel& model = options.costModel ? *options.costModel : builtinCostModel();
      const ArithmeticChoice arithmetic =
          options.nufftFp32 && options.precision == Precision::exact32acc64
              ? ArithmeticChoice{false, "fp32 (asked for)"}
              : chooseNufftArithmetic(precisionName(options.precision), options.upsampling, options.tolerance,
                                      options.k, pointCount, model);
      plan = makeNufftPlan(options.tolerance, options.k, pointCount, arithmetic.fp64, options.upsampling, model);
      plan.arithmeticWhy = arithmetic.why;
    }
    static_assert(gpu::kOpRows % gpu::kOpAlign == 0 && gpu::kOpCols % gpu::kOpAlign == 0);
    // The device computes ωy ∈ [−K/2, 0] × ωx ∈ [−K/2, K/2] (outer_product.comp) from tables of ω ∈ [−K/2, 0],
    // padded to whole packs of the outer product's loads; everything else is the mirror S(−ω) = conj S(ω).
    half = k / 2, rows = half + 1, cols = 2 * half + 1;
    width = (half + gpu::kOpAlign) / gpu::kOpAlign * gpu::kOpAlign;
    lanes = options.lanes > 0 ? std::uint32_t(options.lanes) : gpu::kOpLanes;
    tileCols = options.tileCols > 0 ? std::uint32_t(options.tileCols) : mode.tileCols;
    if (tileCols % gpu::kOpAlign)
      throw Error(Exit::internal, "SpectrumOptions::tileCols must be a multiple of " + std::to_string(gpu::kOpAlign));
    chunk = std::min(n, gpu::kSampleChunk);
    static_assert(gpu::kSampleChunk % gpu::kOpBlock == 0 && gpu::kOpBlock % gpu::kOpUnroll == 0);

    // Realizations per submission: every buffer must fit the device's storage-buffer range (capped at 64 MiB for
    // the direct path), and the tables its texel-buffer limit (16-byte texels; Vulkan guarantees only 65 536).
    // The NUFFT's fine grids and the state may use the whole range (K = 2048 needs 67 MB of fp64 state).
    const bool direct = method == Method::direct;
    const std::uint64_t range =
        std::min<std::uint64_t>(ctx.properties.limits.maxStorageBufferRange,
                                options.storageLimit > 0 ? options.storageLimit : ~std::uint64_t(0));
    const std::uint64_t limit = direct ? std::min<std::uint64_t>(range, 1ull << 26) : range;
    const std::uint64_t texelLimit = 16 * std::uint64_t(ctx.properties.limits.maxTexelBufferElements);
    const std::uint64_t tableBytes = std::uint64_t(wholeBlocks(chunk)) * width * mode.tableElement,
                        pointBytes = std::uint64_t(n) * 8;
    // Bands of rows: one, unless the state or one realization's spectra would exceed the limit (K = 4096).
    const std::uint64_t rowBytes = std::uint64_t(cols) * std::max(mode.stateElement, mode.spectrumElement);
    const std::uint64_t maxRows = limit / rowBytes / gpu::kOpAlign * gpu::kOpAlign;
    bands = maxRows == 0 ? 0 : ceilDiv(rows, std::uint32_t(std::min<std::uint64_t>(maxRows, rows)));
    bandRows = bands == 0 ? 0 : (ceilDiv(rows, bands) + gpu::kOpAlign - 1) / gpu::kOpAlign * gpu::kOpAlign;
    if (bands == 1) bandRows = rows;
    if (bands > 0) bands = ceilDiv(rows, bandRows);
    const std::uint64_t spectrumBytes = std::uint64_t(bandRows) * cols * mode.spectrumElement;
    std::uint64_t fit = bands == 0 ? 0 : limit / std::max({tableBytes, pointBytes, spectrumBytes});
    if (direct) fit = std::min(fit, texelLimit / tableBytes);
    NufftLayout layout;
    if (method == Method::nufft) {
      const std::uint64_t fineBytes = NufftSpectrum::bytesPerRealization(plan);
      if (fineBytes <= range) {
        layout = {plan.fine, 1};
        fit = std::min(fit, range / fineBytes);
        // On a CPU device (lavapipe) the FFT passes run fastest while a submission's grids stay in the caches:
        // 20 realizations of a 1024² grid per submission took 1.6× the FFT time of 4 on the 2-core EPYC
        // (docs/nufft.md). A GPU keeps the largest batch that fits.
        if (ctx.properties.deviceType == VK_PHYSICAL_DEVICE_TYPE_CPU)
          fit = std::min<std::uint64_t>(fit, std::max<std::uint64_t>(1, kCpuNufftBatchBytes / fineBytes));
      } else {
        layout = NufftSpectrum::bandedLayout(plan, range);
        fit = std::min<std::uint64_t>(fit, 1);
      }
    }
    batch = std::uint32_t(std::min<std::uint64_t>({fit, 64, std::uint64_t(options.realizations)}));
    if (options.batch > 0) {
      batch = std::min(batch, std::uint32_t(options.batch));
    } else if (method == Method::nufft && batch > 0) {
      batch = NufftSpectrum::evenBatch(std::uint64_t(options.realizations), batch);
    }
    if (batch == 0)
      throw Error(Exit::usage,
                  "N = " + std::to_string(n) + ", K = " + std::to_string(k) +
                      " needs buffers larger than the device's storage- or texel-buffer limits for one realization");

    st = {vk::createProgram(ctx, mode.phasors, 3, sizeof(gpu::PhasorPush), {gpu::kPhasorGroup}),
          vk::createProgram(ctx, mode.outerProduct,
                            {VK_DESCRIPTOR_TYPE_STORAGE_TEXEL_BUFFER, VK_DESCRIPTOR_TYPE_STORAGE_TEXEL_BUFFER,
                             VK_DESCRIPTOR_TYPE_STORAGE_BUFFER},
                            sizeof(gpu::OuterProductPush), {lanes, tileCols}),
          vk::createProgram(ctx, mode.accumulate, 2, sizeof(gpu::AccumulatePush), {gpu::kAccumulateGroup})};
    points = vk::createBuffer(ctx, batch * pointBytes, Memory::host);
    // The NUFFT path has no tables (one pack each keeps the warm-up's bindings valid).
    tableX = vk::createBuffer(ctx, direct ? batch * tableBytes : 16 * gpu::kOpAlign, Memory::device);
    tableY = vk::createBuffer(ctx, direct ? batch * tableBytes : 16 * gpu::kOpAlign, Memory::device);
    spectrum = vk::createBuffer(ctx, batch * spectrumBytes, Memory::device);
    for (std::uint32_t b = 0; b < bands; ++b) states.push_back(vk::createBuffer(ctx, bandBytes(b), Memory::device));
    readback = vk::createBuffer(ctx, bandBytes(0), Memory::host);
    if (!direct)
      nufft = std::make_unique<NufftSpectrum>(ctx, plan, layout, pointCount, int(batch), mode.spectrumElement == 16);
    timer = std::make_unique<vk::GpuTimer>(
        ctx, 4 + (direct ? bands * (1 + 2 * ceilDiv(n, chunk)) : nufft->marks() + 2 * bands));
    kept.n = pointCount;
    // The outer product reads the tables as texels (see shaders/spectrum/outer_product.comp).
    vk::createTexelView(ctx, tableX), vk::createTexelView(ctx, tableY);
    vk::submitAndWait(ctx, [&](VkCommandBuffer cmd) {
      for (const Buffer& state : states) vkCmdFillBuffer(cmd, state.buffer, 0, VK_WHOLE_SIZE, 0);
      warmUp(cmd, points);
      gpu::PhasorPush phasorPush{};
      gpu::OuterProductPush opPush{};
      gpu::AccumulatePush accPush{};
      vk::dispatch(ctx, cmd, st.phasors, {&points, &tableX, &tableY}, &phasorPush, 1);
      vk::dispatch(ctx, cmd, st.outerProduct, {&tableY, &tableX, &spectrum}, &opPush, 1);
      vk::dispatch(ctx, cmd, st.accumulate, {&spectrum, &states[0]}, &accPush, 1);
      if (nufft) nufft->warmUp(cmd, points, spectrum);
      vk::computeBarrier(cmd);
    });
    if (options.resume) restore(*options.resume);
    undo.dismiss();
  }
  ~Impl() { destroy(); }

  void destroy() {
    nufft.reset();
    timer.reset();
    for (Buffer* b : {&spectrum, &points, &tableX, &tableY, &readback})
      if (b->buffer) vk::destroyBuffer(ctx, *b);
    for (Buffer& b : states) vk::destroyBuffer(ctx, b);
    states.clear();
    for (vk::Program* p : {&st.phasors, &st.outerProduct, &st.accumulate})
      if (p->pipeline) vk::destroyProgram(ctx, *p);
    if (release) release();
    release = nullptr;
  }

  int add(int wanted) {
    const std::uint32_t count = std::min<std::uint32_t>(batch, std::uint32_t(std::max(wanted, 0)));
    if (count == 0) return 0;
    vk::submitAndWait(ctx, [&](VkCommandBuffer cmd) {
      timer->reset(cmd);
      fill(cmd, std::uint32_t(options.first + done), count, points);
      vk::computeBarrier(cmd);
      timer->mark(cmd, "sampler");

      if (nufft) nufft->record(cmd, points, count, *timer);
      for (std::uint32_t b = 0; b < bands; ++b) {
        const std::uint32_t row0 = b * bandRows, bandElements = rowsOf(b) * cols;
        if (nufft) nufft->recordDeconvolve(cmd, count, row0, rowsOf(b), spectrum, *timer);
        // One pass per sample chunk: phasor tables of the chunk, then its outer product added into S (fp32 or
        // fp64 by mode). A band recomputes the tables: O(N·K) against the outer product's O(N·K·rows).
        for (std::uint32_t sample0 = 0; sample0 < n && !nufft; sample0 += chunk) {
          const std::uint32_t chunkPoints = std::min(chunk, n - sample0), samples = wholeBlocks(chunkPoints);
          gpu::PhasorPush phasorPush{n, sample0, samples, chunkPoints, width, -int(k / 2), count};
          const Groups phasorGroups = splitGroups(ceilDiv(count * samples * width / 2, gpu::kPhasorGroup));
          vk::dispatch(ctx, cmd, st.phasors, {&points, &tableX, &tableY}, &phasorPush, phasorGroups.x, phasorGroups.y,
                       1);
          vk::computeBarrier(cmd);
          timer->mark(cmd, "phasors");
          gpu::OuterProductPush push{samples, sample0 > 0 ? 1u : 0u, width, rowsOf(b), half + 1, count, n, row0};
          const std::uint32_t tiles = ceilDiv(rowsOf(b), gpu::kOpRows) * ceilDiv(half + 1, tileCols);
          const Groups groups = splitGroups(ceilDiv(count * tiles, lanes));
          vk::dispatch(ctx, cmd, st.outerProduct, {&tableY, &tableX, &spectrum}, &push, groups.x, groups.y, 1);
          vk::computeBarrier(cmd);
          timer->mark(cmd, "outer_product");
        }
        gpu::AccumulatePush push{std::uint32_t(done), bandElements, count};
        const Groups groups = splitGroups(ceilDiv(bandElements, gpu::kAccumulateGroup));
        vk::dispatch(ctx, cmd, st.accumulate, {&spectrum, &states[b]}, &push, groups.x, groups.y, 1);
        vk::computeBarrier(cmd);
        timer->mark(cmd, "accumulate");
      }
    });
    timer->collect();
    const auto* words = static_cast<const std::uint32_t*>(points.mapped);
    const std::size_t keep = options.keepAllPoints ? count : (done == resumed ? 1 : 0);
    kept.xy.insert(kept.xy.end(), words, words + 2 * keep * n);
    kept.realizations += int(keep);
    done += int(count);
    return int(count);
  }

  std::uint32_t rowsOf(std::uint32_t band) const { return std::min(bandRows, rows - band * bandRows); }
  std::uint64_t bandBytes(std::uint32_t band) const { return std::uint64_t(rowsOf(band)) * cols * mode.stateElement; }
  // Values (4 per element) before band b's in the whole grid's state.
  std::size_t bandOffset(std::uint32_t band) const { return 4 * std::size_t(band) * bandRows * cols; }

  void copyState(std::uint32_t band, bool toDevice) {
    vk::submitAndWait(ctx, [&](VkCommandBuffer cmd) {
      VkBufferCopy copy{0, 0, bandBytes(band)};
      if (toDevice)
        vkCmdCopyBuffer(cmd, readback.buffer, states[band].buffer, 1, &copy);
      else
        vkCmdCopyBuffer(cmd, states[band].buffer, readback.buffer, 1, &copy);
      vk::computeBarrier(cmd);
    });
  }

  // The Welford state (mean.re, mean.im, m2.re, m2.im) per element, fp32 or fp64 by mode; fp32 widens exactly.
  Accumulator readState() {
    Accumulator a{options.k, done, std::vector<double>(4 * std::size_t(rows) * cols)};
    for (std::uint32_t b = 0; b < bands; ++b) {
      copyState(b, false);
      double* out = a.values.data() + bandOffset(b);
      for (std::size_t i = 0; i < 4 * std::size_t(rowsOf(b)) * cols; ++i)
        out[i] = mode.stateElement == 32 ? static_cast<const double*>(readback.mapped)[i]
                                         : double(static_cast<const float*>(readback.mapped)[i]);
    }
    return a;
  }

  // Uploads a checkpoint's state: accumulation continues after its realizations.
  void restore(const Accumulator& r) {
    if (r.k != options.k || r.values.size() != 4 * std::size_t(rows) * cols || r.count > options.realizations)
      throw Error(Exit::internal, "computeSpectrum: the checkpoint does not fit the run");
    for (std::uint32_t b = 0; b < bands; ++b) {
      const double* in = r.values.data() + bandOffset(b);
      for (std::size_t i = 0; i < 4 * std::size_t(rowsOf(b)) * cols; ++i)
        if (mode.stateElement == 32)
          static_cast<double*>(readback.mapped)[i] = in[i];
        else
          static_cast<float*>(readback.mapped)[i] = float(in[i]);  // written from fp32: exact
      copyState(b, true);
    }
    done = resumed = int(r.count);
  }

  SpectrumResult result() {
    SpectrumResult result;
    result.batch = int(batch);
    result.bands = int(bands);
    if (nufft) result.nufftLayout = nufft->layout();
    result.method = method;
    result.methodWhy = methodWhy;
    if (method == Method::nufft) result.nufft = plan;
    result.points = kept;
    result.pointsFirst = resumed;
    result.state = readState();
    result.stats = finalizeAccumulator(result.state, int(n));
    result.gpuMs = timer->totalsMs();
    result.wallMs = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    return result;
  }
};

namespace {

SpectrumResult computeAll(SpectrumAccumulator& acc, const SpectrumOptions& options) {
  const int total = options.realizations;
  auto lastCheckpoint = std::chrono::steady_clock::now();
  for (int done = acc.done(); done < total;) {
    done += acc.add(total - done);
    if (options.progress) options.progress(done, total);
    const auto now = std::chrono::steady_clock::now();
    if (options.checkpoint && done < total &&
        std::chrono::duration<double>(now - lastCheckpoint).count() >= options.checkpointSeconds) {
      options.checkpoint(acc.state());
      lastCheckpoint = now;
    }
  }
  return acc.result();
}

}  // namespace

const char* precisionName(Precision p) {
  switch (p) {
    case Precision::naive32:
      return "naive32";
    case Precision::exact32:
      return "exact32";
    case Precision::exact32acc64:
      return "exact32-acc64";
    default:
      return "fp64";
  }
}

Precision parsePrecision(const std::string& name) {
  std::string known;
  for (Precision p : kPrecisions) {
    if (name == precisionName(p)) return p;
    known += std::string(known.empty() ? "" : ", ") + precisionName(p);
  }
  throw Error(Exit::usage, "unknown precision mode '" + name + "' (known: " + known + ")");
}

MethodChoice chooseMethod(const SpectrumOptions& options, int n) {
  if (options.method == Method::automatic && options.precision == Precision::naive32)
    return {Method::direct, "auto: the direct sum, naive32 has no NUFFT variant"};
  return chooseMethod(options.method, n, options.k, options.tolerance, precisionName(options.precision),
                      options.costModel ? *options.costModel : builtinCostModel(), options.upsampling);
}

double SpectrumResult::spectrumMs() const {
  double ms = 0;
  for (const char* stage : kSpectrumStages) ms += gpuMs.count(stage) ? gpuMs.at(stage) : 0;
  return ms;
}

double outerProductFlops(int n, int k) {
  const double half = k / 2 + 1;
  return 8.0 * n * half * half;
}

bool needsFloat64(Precision p) { return p == Precision::exact32acc64 || p == Precision::fp64; }

SpectrumAccumulator::SpectrumAccumulator(vk::Context& ctx, const SamplerRun& run, const SpectrumOptions& options) {
  // Impl owns the stage from here: it destroys it, also when its constructor throws.
  auto samplers = std::make_shared<SamplerStage>(createSamplerStage(ctx));
  impl_ = std::make_unique<Impl>(
      ctx, run.n, options,
      [&ctx, samplers, run](VkCommandBuffer cmd, std::uint32_t first, std::uint32_t count, const Buffer& points) {
        recordSampler(ctx, *samplers, cmd, run, first, int(count), points);
      },
      [&](VkCommandBuffer cmd, const Buffer& points) { warmUpSamplerStage(ctx, *samplers, cmd, points); },
      [&ctx, samplers] { destroySamplerStage(ctx, *samplers); });
}

SpectrumAccumulator::SpectrumAccumulator(vk::Context& ctx, const PointSet& given, const SpectrumOptions& options) {
  impl_ = std::make_unique<Impl>(
      ctx, given.n, options,
      [&given](VkCommandBuffer, std::uint32_t first, std::uint32_t count, const Buffer& points) {
        const std::size_t words = 2 * std::size_t(given.n);
        std::memcpy(points.mapped, given.xy.data() + std::size_t(first) * words, count * words * sizeof(std::uint32_t));
      },
      [](VkCommandBuffer, const Buffer&) {}, nullptr);
}

SpectrumAccumulator::~SpectrumAccumulator() = default;
int SpectrumAccumulator::add(int count) { return impl_->add(count); }
int SpectrumAccumulator::done() const { return impl_->done; }
int SpectrumAccumulator::batch() const { return int(impl_->batch); }
SpectrumResult SpectrumAccumulator::result() { return impl_->result(); }
Accumulator SpectrumAccumulator::state() { return impl_->readState(); }

SpectrumResult computeSpectrum(vk::Context& ctx, const SamplerRun& run, const SpectrumOptions& options) {
  SpectrumAccumulator acc(ctx, run, options);
  return computeAll(acc, options);
}

SpectrumResult computeSpectrumOfPoints(vk::Context& ctx, const PointSet& given, const SpectrumOptions& options) {
  if (given.realizations < options.first + options.realizations)
    throw Error(Exit::internal, "computeSpectrumOfPoints: realizations do not match the options");
  SpectrumAccumulator acc(ctx, given, options);
  return computeAll(acc, options);
}

}  // namespace stochspec
