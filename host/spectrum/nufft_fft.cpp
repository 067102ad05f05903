#include "spectrum/nufft_fft.h"

#include <vkFFT.h>

#include <string>

#include "common/error.h"
#include "vk/buffer.h"

namespace stochspec {
namespace {

struct Plan {
  std::vector<VkBuffer> buffers;  // VkFFT keeps pointers to these six: they must not move after planning
  std::vector<std::uint64_t> bytes;
  // The columns' pass out of place from the rows, which it reads with their own stride (nf/2 + 1 complex values),
  // when there is one band and one segment: none of nufft_crop.comp's copy then.
  VkBuffer input = VK_NULL_HANDLE;
  std::uint64_t inputBytes = 0, inputStride = 0;
  // Ours where the data lie in several buffers: VkFFT's own scratch for its four-step FFTs (a long axis, nf = 8192)
  // is one buffer of their total size, over the storage-buffer range that made the segments.
  std::vector<VkBuffer> temps;
  std::vector<std::uint64_t> tempBytes;
  VkFFTApplication app{};
  bool planned = false;
};

// One in-place pass: the 2D transform of `sizes` (x contiguous) along the axes not omitted.
void plan(vk::Context& ctx, VkFence& fence, Plan& p, std::uint64_t sizeX, std::uint64_t sizeY, bool r2c, int omitted,
          int batch, bool fp64) {
  VkFFTConfiguration config{};
  config.FFTdim = 2;
  config.size[0] = sizeX, config.size[1] = sizeY;
  config.omitDimension[omitted] = 1;
  config.performR2C = r2c ? 1 : 0;
  config.numberBatches = std::uint64_t(batch);
  config.doublePrecision = fp64 ? 1 : 0;
  config.makeForwardPlanOnly = 1;
  config.physicalDevice = &ctx.physical;
  config.device = &ctx.device;
  config.queue = &ctx.queue;
  config.commandPool = &ctx.commandPool;
  config.fence = &fence;
  config.bufferNum = p.buffers.size();
  config.buffer = p.buffers.data();
  config.bufferSize = p.bytes.data();
  if (p.input) {
    config.isInputFormatted = 1;
    config.inputBufferNum = 1;
    config.inputBuffer = &p.input;
    config.inputBufferSize = &p.inputBytes;
    config.inputBufferStride[0] = p.inputStride;  // the later strides follow from it and the sizes
  }
  if (!p.temps.empty()) {
    config.userTempBuffer = 1;
    config.tempBufferNum = p.temps.size();
    config.tempBuffer = p.temps.data();
    config.tempBufferSize = p.tempBytes.data();
  }
  const VkFFTResult result = initializeVkFFT(&p.app, config);
  if (result != VKFFT_SUCCESS)
    throw Error(Exit::noDevice, "VkFFT could not plan the " + std::string(r2c ? "row" : "column") + " pass of a " +
                                    std::to_string(r2c ? sizeX : sizeY) + "² FFT (VkFFTResult " +
                                    std::to_string(int(result)) + ")");
  p.planned = true;
}

void append(Plan& p, VkCommandBuffer cmd) {
  VkFFTLaunchParams launch{};
  launch.commandBuffer = &cmd;
  const VkFFTResult result = VkFFTAppend(&p.app, -1, &launch);
  if (result != VKFFT_SUCCESS)
    throw Error(Exit::noDevice, "VkFFTAppend failed (VkFFTResult " + std::to_string(int(result)) + ")");
}

}  // namespace

struct FineFft::Impl {
  vk::Context& ctx;
  VkFence fence = VK_NULL_HANDLE;
  Plan rows, columns;
  bool readsRows = false;           // the columns' pass reads the rows in place of a crop (Plan::input)
  std::vector<vk::Buffer> scratch;  // the columns' temps
  explicit Impl(vk::Context& c) : ctx(c) {}
  ~Impl() {
    for (Plan* p : {&rows, &columns})
      if (p->planned) deleteVkFFT(&p->app);
    for (vk::Buffer& b : scratch) vk::destroyBuffer(ctx, b);
    if (fence) vkDestroyFence(ctx.device, fence, nullptr);
  }
};

FineFft::FineFft(vk::Context& ctx, VkBuffer rows, std::uint64_t rowBytes, const std::vector<VkBuffer>& columns,
                 std::uint64_t columnSegmentBytes, int fine, int bandRows, int halfK, int batch, bool fp64)
    : impl_(std::make_unique<Impl>(ctx)) {
  VkFenceCreateInfo fenceInfo{VK_STRUCTURE_TYPE_FENCE_CREATE_INFO};
  vk::check(vkCreateFence(ctx.device, &fenceInfo, nullptr, &impl_->fence), "vkCreateFence");
  impl_->rows.buffers = {rows}, impl_->rows.bytes = {rowBytes};
  impl_->columns.buffers = columns, impl_->columns.bytes.assign(columns.size(), columnSegmentBytes);
  impl_->readsRows = bandRows == fine && columns.size() == 1 && columnPitch(halfK) <= fine / 2 + 1;
  if (impl_->readsRows) {
    // The columns past K/2 it reads are the rows' ωx ∈ (K/2, pitch), not zeros: transformed, and never read.
    impl_->columns.input = rows, impl_->columns.inputBytes = rowBytes;
    impl_->columns.inputStride = std::uint64_t(fine / 2 + 1);
  }
  if (columns.size() > 1)
    for (std::size_t i = 0; i < columns.size(); ++i) {
      impl_->scratch.push_back(vk::createBuffer(ctx, columnSegmentBytes, vk::Memory::device));
      impl_->columns.temps.push_back(impl_->scratch.back().buffer);
      impl_->columns.tempBytes.push_back(columnSegmentBytes);
    }
  // Rows: real to complex along x (VkFFT's R2C is along its first axis), y omitted.
  plan(ctx, impl_->fence, impl_->rows, std::uint64_t(fine), std::uint64_t(bandRows), true, 1, batch, fp64);
  // Columns: complex along y of the kept columns, x omitted.
  plan(ctx, impl_->fence, impl_->columns, std::uint64_t(columnPitch(halfK)), std::uint64_t(fine), false, 0, batch,
       fp64);
}

FineFft::~FineFft() = default;

void FineFft::recordRows(VkCommandBuffer cmd) { append(impl_->rows, cmd); }
void FineFft::recordColumns(VkCommandBuffer cmd) { append(impl_->columns, cmd); }
bool FineFft::columnsReadRows() const { return impl_->readsRows; }

std::uint64_t FineFft::rowBytes(int fine, int rows, bool fp64) {
  return std::uint64_t(rows) * std::uint64_t(fine + 2) * (fp64 ? 8 : 4);
}

int FineFft::columnPitch(int halfK) {
  for (int pitch = halfK + 1;; ++pitch) {
    int rest = pitch;
    for (int prime : {2, 3, 5, 7})
      while (rest % prime == 0) rest /= prime;
    if (rest == 1) return pitch;
  }
}

std::uint64_t FineFft::columnBytes(int fine, int halfK, bool fp64) {
  return std::uint64_t(fine) * std::uint64_t(columnPitch(halfK)) * (fp64 ? 16 : 8);
}

}  // namespace stochspec
