// VkFFT (Debian libvkfft-dev, Vulkan backend) behind one small interface: a batched forward 2D C2C FFT in
// place on a buffer of nf×nf complex values per realization (fp32 or fp64). The only file that includes
// vkFFT.h (the corrected copy cmake/vkfft.cmake writes into the build tree).
#pragma once

#include <vulkan/vulkan.h>

#include <cstdint>
#include <memory>

#include "vk/context.h"

namespace stochspec {

class FineFft {
 public:
  // Plans the FFT (VkFFT compiles its shaders with glslang here). Throws Error(Exit::noDevice) on failure.
  FineFft(vk::Context& ctx, VkBuffer buffer, std::uint64_t bytes, int fine, int batch, bool fp64);
  ~FineFft();
  FineFft(const FineFft&) = delete;
  FineFft& operator=(const FineFft&) = delete;
  // Records the forward transform F[k] = Σ f[i] exp(−2πi k·i/nf) of every realization, in place.
  void record(VkCommandBuffer cmd);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace stochspec
