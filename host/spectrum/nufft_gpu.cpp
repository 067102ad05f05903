#include "spectrum/nufft_gpu.h"

#include <algorithm>
#include <cstring>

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

}  // namespace

struct NufftSpectrum::Impl {
  vk::Context& ctx;
  NufftPlan plan;
  std::uint32_t n, batch, nf, half, pitch;
  std::uint64_t cells;  // nf² per realization
  vk::Program spread, convert, crop, deconvolve;
  vk::Buffer coef, correction, grid, rows, columns;
  std::unique_ptr<FineFft> fft;

  Impl(vk::Context& c, const NufftPlan& p, int points, int b, bool spectrum64)
      : ctx(c), plan(p), n(std::uint32_t(points)), batch(std::uint32_t(b)) {
    ScopeExit undo([&] { destroy(); });
    nf = std::uint32_t(plan.fine), half = std::uint32_t(plan.k / 2),
    pitch = std::uint32_t(FineFft::columnPitch(plan.k / 2));
    cells = std::uint64_t(nf) * nf;
    const std::uint64_t real = plan.fp64 ? 8 : 4;
    if (plan.fp64 && !ctx.info.float64)
      throw Error(Exit::noDevice, "device lacks shaderFloat64, needed by the fp64 NUFFT");
    if (!ctx.info.int64Atomics)
      throw Error(Exit::noDevice, "device lacks shaderBufferInt64Atomics, needed by the NUFFT's spreading");
    const std::string precision = plan.fp64 ? "fp64" : "fp32";
    spread = vk::createProgram(ctx, "nufft_spread_" + precision, 3, sizeof(gpu::NufftSpreadPush), {gpu::kNufftGroup});
    convert =
        vk::createProgram(ctx, "nufft_convert_" + precision, 2, sizeof(gpu::NufftConvertPush), {gpu::kNufftGroup});
    crop = vk::createProgram(ctx, "nufft_crop_" + precision, 2, sizeof(gpu::NufftCropPush), {gpu::kNufftGroup});
    deconvolve =
        vk::createProgram(ctx, std::string("nufft_deconvolve_") + (plan.fp64 ? "fp64" : (spectrum64 ? "s64" : "s32")),
                          3, sizeof(gpu::NufftDeconvolvePush), {gpu::kNufftGroup});
    coef = vk::createBuffer(ctx, plan.coef.size() * real, vk::Memory::host);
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
    grid = vk::createBuffer(ctx, batch * cells * 8, vk::Memory::device);
    rows = vk::createBuffer(ctx, batch * FineFft::rowBytes(plan.fine, plan.fp64), vk::Memory::device);
    columns = vk::createBuffer(ctx, batch * FineFft::columnBytes(plan.fine, plan.k / 2, plan.fp64), vk::Memory::device);
    vk::submitAndWait(ctx, [&](VkCommandBuffer cmd) { vkCmdFillBuffer(cmd, grid.buffer, 0, VK_WHOLE_SIZE, 0); });
    fft = std::make_unique<FineFft>(ctx, rows.buffer, rows.size, columns.buffer, columns.size, int(nf), int(half),
                                    int(batch), plan.fp64);
    undo.dismiss();
  }
  ~Impl() { destroy(); }

  void destroy() {
    fft.reset();
    for (vk::Buffer* b : {&coef, &correction, &grid, &rows, &columns})
      if (b->buffer) vk::destroyBuffer(ctx, *b);
    for (vk::Program* p : {&spread, &convert, &crop, &deconvolve})
      if (p->pipeline) vk::destroyProgram(ctx, *p);
  }

  void recordSpread(VkCommandBuffer cmd, const vk::Buffer& points, std::uint32_t count) {
    gpu::NufftSpreadPush sp{n, nf, std::uint32_t(plan.width), std::uint32_t(plan.degree), count, plan.scaleBits};
    dispatchLinear(ctx, cmd, spread, {&points, &coef, &grid}, &sp, std::uint64_t(count) * n);
  }

  void record(VkCommandBuffer cmd, const vk::Buffer& points, std::uint32_t count, const vk::Buffer& spectrum,
              vk::GpuTimer* timer) {
    recordSpread(cmd, points, count);
    vk::computeBarrier(cmd);
    if (timer) timer->mark(cmd, "spread");
    gpu::NufftConvertPush cp{nf, plan.scaleBits};
    dispatchRows(ctx, cmd, convert, {&grid, &rows}, &cp, nf, nf, count);
    vk::computeBarrier(cmd);
    if (timer) timer->mark(cmd, "convert");
    // VkFFT transforms the whole batch; realizations past `count` hold the previous batch's (unused) values.
    // The crop between its passes counts as the FFT's: it is what makes the second pass a quarter.
    fft->recordRows(cmd);
    vk::computeBarrier(cmd);
    gpu::NufftCropPush crp{nf, half, pitch};
    dispatchRows(ctx, cmd, crop, {&rows, &columns}, &crp, pitch, nf, count);
    vk::computeBarrier(cmd);
    fft->recordColumns(cmd);
    vk::computeBarrier(cmd);
    if (timer) timer->mark(cmd, "fft");
    gpu::NufftDeconvolvePush dp{nf, half, pitch};
    dispatchRows(ctx, cmd, deconvolve, {&columns, &correction, &spectrum}, &dp, 2 * half + 1, half + 1, count);
    vk::computeBarrier(cmd);
    if (timer) timer->mark(cmd, "deconvolve");
  }
};

NufftSpectrum::NufftSpectrum(vk::Context& ctx, const NufftPlan& plan, int n, int batch, bool spectrum64)
    : impl_(std::make_unique<Impl>(ctx, plan, n, batch, spectrum64)) {}
NufftSpectrum::~NufftSpectrum() = default;

std::uint64_t NufftSpectrum::bytesPerRealization(const NufftPlan& plan) {
  const std::uint64_t fixedPoint = std::uint64_t(plan.fine) * std::uint64_t(plan.fine) * 8;
  return std::max(
      {fixedPoint, FineFft::rowBytes(plan.fine, plan.fp64), FineFft::columnBytes(plan.fine, plan.k / 2, plan.fp64)});
}

void NufftSpectrum::record(VkCommandBuffer cmd, const vk::Buffer& points, std::uint32_t count,
                           const vk::Buffer& spectrum, vk::GpuTimer& timer) {
  impl_->record(cmd, points, count, spectrum, &timer);
}

void NufftSpectrum::warmUp(VkCommandBuffer cmd, const vk::Buffer& points, const vk::Buffer& spectrum) {
  // Zero points spread nothing; the grid stays 0.
  gpu::NufftSpreadPush sp{};
  vk::dispatch(impl_->ctx, cmd, impl_->spread, {&points, &impl_->coef, &impl_->grid}, &sp, 1);
  gpu::NufftConvertPush cp{};
  vk::dispatch(impl_->ctx, cmd, impl_->convert, {&impl_->grid, &impl_->rows}, &cp, 1);
  // llvmpipe compiles a pipeline at its first dispatch: VkFFT's take seconds, which are not the spectrum's time.
  vk::computeBarrier(cmd);
  impl_->fft->recordRows(cmd);
  vk::computeBarrier(cmd);
  gpu::NufftCropPush crp{};
  vk::dispatch(impl_->ctx, cmd, impl_->crop, {&impl_->rows, &impl_->columns}, &crp, 1);
  vk::computeBarrier(cmd);
  impl_->fft->recordColumns(cmd);
  vk::computeBarrier(cmd);
  gpu::NufftDeconvolvePush dp{};
  vk::dispatch(impl_->ctx, cmd, impl_->deconvolve, {&impl_->columns, &impl_->correction, &spectrum}, &dp, 1);
  vk::computeBarrier(cmd);
}

std::vector<std::int64_t> NufftSpectrum::spreadGrids(const vk::Buffer& points, std::uint32_t count) {
  Impl& s = *impl_;
  const VkDeviceSize bytes = count * s.cells * sizeof(std::int64_t);
  vk::Buffer host = vk::createBuffer(s.ctx, bytes, vk::Memory::host);
  ScopeExit release([&] { vk::destroyBuffer(s.ctx, host); });
  vk::submitAndWait(s.ctx, [&](VkCommandBuffer cmd) {
    s.recordSpread(cmd, points, count);
    vk::computeBarrier(cmd);
    const VkBufferCopy region{0, 0, bytes};
    vkCmdCopyBuffer(cmd, s.grid.buffer, host.buffer, 1, &region);
    vk::computeBarrier(cmd);
    vkCmdFillBuffer(cmd, s.grid.buffer, 0, VK_WHOLE_SIZE, 0);  // as the convert stage leaves it
    vk::computeBarrier(cmd);
  });
  const auto* cells = static_cast<const std::int64_t*>(host.mapped);
  return {cells, cells + count * s.cells};
}

}  // namespace stochspec
