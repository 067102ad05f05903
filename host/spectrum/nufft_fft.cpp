#include "spectrum/nufft_fft.h"

#include <vkFFT.h>

#include <string>

#include "common/error.h"

namespace stochspec {
namespace {

struct Plan {
  VkBuffer buffer;
  std::uint64_t bytes;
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
  config.buffer = &p.buffer;
  config.bufferSize = &p.bytes;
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
  Impl(vk::Context& c, VkBuffer r, std::uint64_t rb, VkBuffer cl, std::uint64_t cb)
      : ctx(c), rows{r, rb}, columns{cl, cb} {}
  ~Impl() {
    for (Plan* p : {&rows, &columns})
      if (p->planned) deleteVkFFT(&p->app);
    if (fence) vkDestroyFence(ctx.device, fence, nullptr);
  }
};

FineFft::FineFft(vk::Context& ctx, VkBuffer rows, std::uint64_t rowBytes, VkBuffer columns, std::uint64_t columnBytes,
                 int fine, int halfK, int batch, bool fp64)
    : impl_(std::make_unique<Impl>(ctx, rows, rowBytes, columns, columnBytes)) {
  VkFenceCreateInfo fenceInfo{VK_STRUCTURE_TYPE_FENCE_CREATE_INFO};
  vk::check(vkCreateFence(ctx.device, &fenceInfo, nullptr, &impl_->fence), "vkCreateFence");
  const auto nf = std::uint64_t(fine);
  // Rows: real to complex along x (VkFFT's R2C is along its first axis), y omitted.
  plan(ctx, impl_->fence, impl_->rows, nf, nf, true, 1, batch, fp64);
  // Columns: complex along y of the kept columns, x omitted.
  plan(ctx, impl_->fence, impl_->columns, std::uint64_t(columnPitch(halfK)), nf, false, 0, batch, fp64);
}

FineFft::~FineFft() = default;

void FineFft::recordRows(VkCommandBuffer cmd) { append(impl_->rows, cmd); }
void FineFft::recordColumns(VkCommandBuffer cmd) { append(impl_->columns, cmd); }

std::uint64_t FineFft::rowBytes(int fine, bool fp64) {
  return std::uint64_t(fine) * std::uint64_t(fine + 2) * (fp64 ? 8 : 4);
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
