#include "spectrum/nufft_gpu.h"

#include <algorithm>
#include <cstring>
#include <functional>

#include "common/error.h"
#include "common/scope_exit.h"
#include "shared.h"
#include "spectrum/nufft_fft.h"
#include "vk/program.h"

namespace stochspec {
namespace {

std::uint32_t ceilDiv(std::uint64_t a, std::uint32_t b) { return std::uint32_t((a + b - 1) / b); }

// Over 65 535 workgroups the dispatch goes over two dimensions; the shaders number the groups back.
void dispatchLinear(vk::Context& ctx, VkCommandBuffer cmd, const vk::Program& program,
                    std::initializer_list<const vk::Buffer*> buffers, const void* push, std::uint64_t invocations) {
  const std::uint32_t groups = std::max<std::uint32_t>(1, ceilDiv(invocations, gpu::kNufftGroup));
  const std::uint32_t rows = ceilDiv(groups, 65535);
  vk::dispatch(ctx, cmd, program, buffers, push, ceilDiv(groups, rows), rows, 1);
}

// Rows of `length` elements, `rows` per realization (shared.h: one row per workgroup row).
void dispatchRows(vk::Context& ctx, VkCommandBuffer cmd, const vk::Program& program,
                  std::initializer_list<const vk::Buffer*> buffers, const void* push, std::uint32_t length,
                  std::uint32_t rows, std::uint32_t realizations) {
  vk::dispatch(ctx, cmd, program, buffers, push, ceilDiv(length, gpu::kNufftGroup), rows, realizations);
}

// The first `count` elements of `source` after the commands `record` records, in one submission with what `then`
// records after the copy (the tests' views of one stage).
template <typename T>
std::vector<T> readBack(vk::Context& ctx, const vk::Buffer& source, std::uint64_t count,
                        const std::function<void(VkCommandBuffer)>& record,
                        const std::function<void(VkCommandBuffer)>& then = {}) {
  const VkDeviceSize bytes = count * sizeof(T);
  vk::Buffer host = vk::createBuffer(ctx, bytes, vk::Memory::host);
  ScopeExit release([&] { vk::destroyBuffer(ctx, host); });
  vk::submitAndWait(ctx, [&](VkCommandBuffer cmd) {
    record(cmd);
    vk::computeBarrier(cmd);
    const VkBufferCopy region{0, 0, bytes};
    vkCmdCopyBuffer(cmd, source.buffer, host.buffer, 1, &region);
    vk::computeBarrier(cmd);
    if (then) then(cmd);
  });
  const auto* values = static_cast<const T*>(host.mapped);
  return {values, values + count};
}

}  // namespace

struct NufftSpectrum::Impl {
  vk::Context& ctx;
  NufftPlan plan;
  NufftLayout layout;
  std::uint32_t n, batch, nf, half, pitch, bands, segmentRows, tileBits;
  vk::Program binCount, binScan, binScatter, spread, convert, crop, deconvolve;
  vk::Buffer coef, correction, counts, offsets, ranks, sorted, grid, rows;
  std::vector<vk::Buffer> columns;  // layout.segments storage segments
  std::unique_ptr<FineFft> fft;

  Impl(vk::Context& c, const NufftPlan& p, const NufftLayout& l, int points, int b, bool spectrum64)
      : ctx(c), plan(p), layout(l), n(std::uint32_t(points)), batch(std::uint32_t(b)) {
    ScopeExit undo([&] { destroy(); });
    nf = std::uint32_t(plan.fine), half = std::uint32_t(plan.k / 2),
    pitch = std::uint32_t(FineFft::columnPitch(plan.k / 2));
    bands = nf / std::uint32_t(layout.bandRows);
    segmentRows = batch * nf / std::uint32_t(layout.segments);
    if ((layout.segments > 1 || bands > 1) && batch != 1)
      throw Error(Exit::internal, "NufftSpectrum: a banded fine grid holds one realization per batch");
    const std::uint64_t real = plan.fp64 ? 8 : 4;
    if (plan.fp64 && !ctx.info.float64)
      throw Error(Exit::noDevice, "device lacks shaderFloat64, needed by the fp64 NUFFT");
    if (!ctx.info.int64Atomics)
      throw Error(Exit::noDevice, "device lacks shaderBufferInt64Atomics, needed by the NUFFT's spreading");
    const std::string precision = plan.fp64 ? "fp64" : "fp32";
    tileBits = std::uint32_t(nufftTileBits(plan.fine));
    binCount = vk::createProgram(ctx, "nufft_bin_count", 5, sizeof(gpu::NufftBinPush), {gpu::kNufftGroup});
    binScan = vk::createProgram(ctx, "nufft_bin_scan", 5, sizeof(gpu::NufftBinPush), {gpu::kNufftGroup});
    binScatter = vk::createProgram(ctx, "nufft_bin_scatter", 5, sizeof(gpu::NufftBinPush), {gpu::kNufftGroup});
    spread = vk::createProgram(
        ctx, "nufft_spread_" + precision,
        {VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER},
        sizeof(gpu::NufftSpreadPush), {gpu::kNufftGroup, std::uint32_t(plan.width), std::uint32_t(plan.degree)});
    convert =
        vk::createProgram(ctx, "nufft_convert_" + precision, 2, sizeof(gpu::NufftConvertPush), {gpu::kNufftGroup});
    crop = vk::createProgram(ctx, "nufft_crop_" + precision, 2, sizeof(gpu::NufftCropPush), {gpu::kNufftGroup});
    deconvolve =
        vk::createProgram(ctx, std::string("nufft_deconvolve_") + (plan.fp64 ? "fp64" : (spectrum64 ? "s64" : "s32")),
                          gpu::kNufftSegments + 2, sizeof(gpu::NufftDeconvolvePush), {gpu::kNufftGroup});
    // The spreading's uniform buffer: its declared size (shared.h limits), zeros past the plan's pieces.
    coef = vk::createBuffer(ctx, gpu::kNufftCoefficients * real, vk::Memory::host);
    std::memset(coef.mapped, 0, coef.size);
    correction = vk::createBuffer(ctx, plan.correction.size() * real, vk::Memory::host);
    for (std::size_t i = 0; i < plan.coef.size(); ++i)
      if (plan.fp64)
        static_cast<double*>(coef.mapped)[i] = plan.coef[i];
      else
        static_cast<float*>(coef.mapped)[i] = float(plan.coef[i]);
    for (std::size_t i = 0; i < plan.correction.size(); ++i)
      if (plan.fp64)
        static_cast<double*>(correction.mapped)[i] = plan.correction[i];
      else
        static_cast<float*>(correction.mapped)[i] = float(plan.correction[i]);
    const std::uint64_t tiles = std::uint64_t(batch) << (2 * tileBits);
    counts = vk::createBuffer(ctx, tiles * 4, vk::Memory::device);
    offsets = vk::createBuffer(ctx, tiles * 4, vk::Memory::device);
    ranks = vk::createBuffer(ctx, std::uint64_t(batch) * n * 4, vk::Memory::device);
    sorted = vk::createBuffer(ctx, std::uint64_t(batch) * n * 8, vk::Memory::device);
    const auto bandRows = std::uint64_t(layout.bandRows);
    grid = vk::createBuffer(ctx, batch * bandRows * nf * 8, vk::Memory::device);
    rows = vk::createBuffer(ctx, batch * FineFft::rowBytes(plan.fine, layout.bandRows, plan.fp64), vk::Memory::device);
    const std::uint64_t segmentBytes =
        batch * FineFft::columnBytes(plan.fine, plan.k / 2, plan.fp64) / std::uint64_t(layout.segments);
    std::vector<VkBuffer> handles;
    for (int i = 0; i < layout.segments; ++i) {
      columns.push_back(vk::createBuffer(ctx, segmentBytes, vk::Memory::device));
      handles.push_back(columns.back().buffer);
    }
    vk::submitAndWait(ctx, [&](VkCommandBuffer cmd) {
      for (const vk::Buffer* zeroed : {&grid, &counts}) vkCmdFillBuffer(cmd, zeroed->buffer, 0, VK_WHOLE_SIZE, 0);
    });
    fft = std::make_unique<FineFft>(ctx, rows.buffer, rows.size, handles, segmentBytes, int(nf), layout.bandRows,
                                    int(half), int(batch), plan.fp64);
    undo.dismiss();
  }
  ~Impl() { destroy(); }

  void destroy() {
    fft.reset();
    for (vk::Buffer* b : {&coef, &correction, &counts, &offsets, &ranks, &sorted, &grid, &rows})
      if (b->buffer) vk::destroyBuffer(ctx, *b);
    for (vk::Buffer& b : columns) vk::destroyBuffer(ctx, b);
    columns.clear();
    for (vk::Program* p : {&binCount, &binScan, &binScatter, &spread, &convert, &crop, &deconvolve})
      if (p->pipeline) vk::destroyProgram(ctx, *p);
  }

  // `points` sorted by tile into `sorted`, as the spreading reads them.
  void recordSort(VkCommandBuffer cmd, const vk::Buffer& points, std::uint32_t count) {
    const gpu::NufftBinPush bp{n, count, tileBits};
    const std::initializer_list<const vk::Buffer*> buffers = {&points, &counts, &offsets, &ranks, &sorted};
    dispatchLinear(ctx, cmd, binCount, buffers, &bp, std::uint64_t(count) * n);
    vk::computeBarrier(cmd);
    dispatchLinear(ctx, cmd, binScan, buffers, &bp, count);
    vk::computeBarrier(cmd);
    dispatchLinear(ctx, cmd, binScatter, buffers, &bp, std::uint64_t(count) * n);
    vk::computeBarrier(cmd);
  }

  void recordSpread(VkCommandBuffer cmd, std::uint32_t count, std::uint32_t row0) {
    const gpu::NufftSpreadPush sp{n, nf, count, plan.scaleBits, row0, std::uint32_t(layout.bandRows)};
    dispatchLinear(ctx, cmd, spread, {&sorted, &coef, &grid}, &sp, std::uint64_t(count) * n);
  }

  // Segment i in the deconvolution's bindings, the first in place of absent ones.
  const vk::Buffer* segment(std::size_t i) const { return &columns[i < columns.size() ? i : 0]; }

  void record(VkCommandBuffer cmd, const vk::Buffer& points, std::uint32_t count, vk::GpuTimer& timer) {
    const auto bandRows = std::uint32_t(layout.bandRows);
    recordSort(cmd, points, count);
    for (std::uint32_t band = 0; band < bands; ++band) {
      const std::uint32_t row0 = band * bandRows;
      recordSpread(cmd, count, row0);
      vk::computeBarrier(cmd);
      timer.mark(cmd, "spread");
      gpu::NufftConvertPush cp{nf, plan.scaleBits};
      dispatchRows(ctx, cmd, convert, {&grid, &rows}, &cp, nf / 2, bandRows, count);
      vk::computeBarrier(cmd);
      timer.mark(cmd, "convert");
      // VkFFT transforms the whole batch; realizations past `count` hold the previous batch's (unused) values.
      // The crop between its passes, where there is one (FineFft::columnsReadRows), counts as the FFT's.
      fft->recordRows(cmd);
      vk::computeBarrier(cmd);
      if (!fft->columnsReadRows()) {
        // A band lies in one segment (bandRows divides segmentRows, or the batch is one segment).
        const std::uint32_t seg = row0 / segmentRows;
        gpu::NufftCropPush crp{nf, half, pitch, row0 - seg * segmentRows};
        dispatchRows(ctx, cmd, crop, {&rows, &columns[seg]}, &crp, pitch, bandRows, count);
        vk::computeBarrier(cmd);
      }
      timer.mark(cmd, "fft");
    }
    fft->recordColumns(cmd);
    vk::computeBarrier(cmd);
    timer.mark(cmd, "fft");
  }

  void recordDeconvolve(VkCommandBuffer cmd, std::uint32_t count, std::uint32_t row0, std::uint32_t outRows,
                        const vk::Buffer& spectrum, vk::GpuTimer* timer) {
    gpu::NufftDeconvolvePush dp{nf, half, pitch, row0, segmentRows};
    dispatchRows(ctx, cmd, deconvolve, {segment(0), segment(1), segment(2), segment(3), &correction, &spectrum}, &dp,
                 2 * half + 1, outRows, count);
    vk::computeBarrier(cmd);
    if (timer) timer->mark(cmd, "deconvolve");
  }
};

NufftSpectrum::NufftSpectrum(vk::Context& ctx, const NufftPlan& plan, const NufftLayout& layout, int n, int batch,
                             bool spectrum64)
    : impl_(std::make_unique<Impl>(ctx, plan, layout, n, batch, spectrum64)) {}
NufftSpectrum::~NufftSpectrum() = default;

std::uint64_t NufftSpectrum::bytesPerRealization(const NufftPlan& plan) {
  const std::uint64_t fixedPoint = std::uint64_t(plan.fine) * std::uint64_t(plan.fine) * 8;
  return std::max({fixedPoint, FineFft::rowBytes(plan.fine, plan.fine, plan.fp64),
                   FineFft::columnBytes(plan.fine, plan.k / 2, plan.fp64)});
}

std::uint32_t NufftSpectrum::evenBatch(std::uint64_t realizations, std::uint32_t most) {
  const std::uint64_t submissions = (realizations + most - 1) / most;
  return std::uint32_t((realizations + submissions - 1) / submissions);
}

NufftLayout NufftSpectrum::bandedLayout(const NufftPlan& plan, std::uint64_t range) {
  NufftLayout layout{plan.fine, 1};
  const std::uint64_t columnBytes = FineFft::columnBytes(plan.fine, plan.k / 2, plan.fp64);
  // Powers of two divide nf = σK (K even) as far as they go; a band lies in one segment when it is no taller.
  while (columnBytes / std::uint64_t(layout.segments) > range && layout.segments < int(gpu::kNufftSegments) &&
         plan.fine % (2 * layout.segments) == 0)
    layout.segments *= 2;
  const auto bandFits = [&](int bandRows) {
    return std::uint64_t(bandRows) * std::uint64_t(plan.fine) * 8 <= range &&
           FineFft::rowBytes(plan.fine, bandRows, plan.fp64) <= range;
  };
  layout.bandRows = plan.fine / layout.segments;
  while (!bandFits(layout.bandRows) && layout.bandRows % 2 == 0) layout.bandRows /= 2;
  if (columnBytes / std::uint64_t(layout.segments) > range || !bandFits(layout.bandRows))
    throw Error(Exit::usage, "K = " + std::to_string(plan.k) + ": the NUFFT's " + std::to_string(plan.fine) +
                                 "² fine grid does not fit the device's storage buffers (" + std::to_string(range) +
                                 " bytes each) in " + std::to_string(gpu::kNufftSegments) + " segments");
  return layout;
}

void NufftSpectrum::record(VkCommandBuffer cmd, const vk::Buffer& points, std::uint32_t count, vk::GpuTimer& timer) {
  impl_->record(cmd, points, count, timer);
}

void NufftSpectrum::recordDeconvolve(VkCommandBuffer cmd, std::uint32_t count, std::uint32_t row0, std::uint32_t rows,
                                     const vk::Buffer& spectrum, vk::GpuTimer& timer) {
  impl_->recordDeconvolve(cmd, count, row0, rows, spectrum, &timer);
}

const NufftLayout& NufftSpectrum::layout() const { return impl_->layout; }
std::uint32_t NufftSpectrum::marks() const { return 3 * impl_->bands + 1; }

void NufftSpectrum::warmUp(VkCommandBuffer cmd, const vk::Buffer& points, const vk::Buffer& spectrum) {
  Impl& s = *impl_;
  // Zero realizations sort and spread nothing; the counts and the grid stay 0.
  s.recordSort(cmd, points, 0);
  s.recordSpread(cmd, 0, 0);
  gpu::NufftConvertPush cp{};
  vk::dispatch(s.ctx, cmd, s.convert, {&s.grid, &s.rows}, &cp, 1);
  // llvmpipe compiles a pipeline at its first dispatch: VkFFT's take seconds, which are not the spectrum's time.
  vk::computeBarrier(cmd);
  s.fft->recordRows(cmd);
  vk::computeBarrier(cmd);
  if (!s.fft->columnsReadRows()) {
    gpu::NufftCropPush crp{};
    vk::dispatch(s.ctx, cmd, s.crop, {&s.rows, &s.columns[0]}, &crp, 1);
    vk::computeBarrier(cmd);
  }
  s.fft->recordColumns(cmd);
  vk::computeBarrier(cmd);
  gpu::NufftDeconvolvePush dp{};
  vk::dispatch(s.ctx, cmd, s.deconvolve,
               {s.segment(0), s.segment(1), s.segment(2), s.segment(3), &s.correction, &spectrum}, &dp, 1);
  vk::computeBarrier(cmd);
}

std::vector<std::uint32_t> NufftSpectrum::sortPoints(const vk::Buffer& points, std::uint32_t count) {
  Impl& s = *impl_;
  return readBack<std::uint32_t>(s.ctx, s.sorted, 2 * count * std::uint64_t(s.n),
                                 [&](VkCommandBuffer cmd) { s.recordSort(cmd, points, count); });
}

std::vector<std::int64_t> NufftSpectrum::spreadGrids(const vk::Buffer& points, std::uint32_t count) {
  Impl& s = *impl_;
  if (s.bands != 1) throw Error(Exit::internal, "NufftSpectrum::spreadGrids: the grid is banded");
  return readBack<std::int64_t>(
      s.ctx, s.grid, count * std::uint64_t(s.nf) * s.nf,
      [&](VkCommandBuffer cmd) {
        s.recordSort(cmd, points, count);
        s.recordSpread(cmd, count, 0);
      },
      [&](VkCommandBuffer cmd) {  // the grid back to 0, as the convert stage leaves it
        vkCmdFillBuffer(cmd, s.grid.buffer, 0, VK_WHOLE_SIZE, 0);
        vk::computeBarrier(cmd);
      });
}

}  // namespace stochspec
