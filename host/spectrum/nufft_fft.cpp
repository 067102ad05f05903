#include "spectrum/nufft_fft.h"

#include <vkFFT.h>

#include <string>

#include "common/error.h"

namespace stochspec {

struct FineFft::Impl {
  vk::Context& ctx;
  VkBuffer buffer;
  std::uint64_t bytes;
  VkFence fence = VK_NULL_HANDLE;
  VkFFTApplication app{};
  bool planned = false;
  explicit Impl(vk::Context& c, VkBuffer b, std::uint64_t n) : ctx(c), buffer(b), bytes(n) {}
  ~Impl() {
    if (planned) deleteVkFFT(&app);
    if (fence) vkDestroyFence(ctx.device, fence, nullptr);
  }
};

FineFft::FineFft(vk::Context& ctx, VkBuffer buffer, std::uint64_t bytes, int fine, int batch, bool fp64)
    : impl_(std::make_unique<Impl>(ctx, buffer, bytes)) {
  VkFenceCreateInfo fenceInfo{VK_STRUCTURE_TYPE_FENCE_CREATE_INFO};
  vk::check(vkCreateFence(ctx.device, &fenceInfo, nullptr, &impl_->fence), "vkCreateFence");
  VkFFTConfiguration config{};
  config.FFTdim = 2;
  config.size[0] = std::uint64_t(fine), config.size[1] = std::uint64_t(fine);
  config.numberBatches = std::uint64_t(batch);
  config.doublePrecision = fp64 ? 1 : 0;
  config.makeForwardPlanOnly = 1;
  config.physicalDevice = &ctx.physical;
  config.device = &ctx.device;
  config.queue = &ctx.queue;
  config.commandPool = &ctx.commandPool;
  config.fence = &impl_->fence;
  config.buffer = &impl_->buffer;
  config.bufferSize = &impl_->bytes;
  const VkFFTResult result = initializeVkFFT(&impl_->app, config);
  if (result != VKFFT_SUCCESS)
    throw Error(Exit::noDevice, "VkFFT could not plan a " + std::to_string(fine) + "² FFT (VkFFTResult " +
                                    std::to_string(int(result)) + ")");
  impl_->planned = true;
}

FineFft::~FineFft() = default;

void FineFft::record(VkCommandBuffer cmd) {
  VkFFTLaunchParams launch{};
  launch.commandBuffer = &cmd;
  const VkFFTResult result = VkFFTAppend(&impl_->app, -1, &launch);
  if (result != VKFFT_SUCCESS)
    throw Error(Exit::noDevice, "VkFFTAppend failed (VkFFTResult " + std::to_string(int(result)) + ")");
}

}  // namespace stochspec
