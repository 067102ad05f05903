// The NUFFT path on the device (docs/nufft.md): spread (int64 fixed-point atomics) → convert → batched 2D FFT
// (VkFFT) → deconvolve and crop into the direct path's per-realization spectrum layout, which accumulate.comp
// then adds to the Welford state as for the direct path.
#pragma once

#include <cstdint>
#include <memory>
#include <vector>

#include "spectrum/nufft.h"
#include "vk/buffer.h"
#include "vk/context.h"
#include "vk/timer.h"

namespace stochspec {

class NufftSpectrum {
 public:
  // spectrum64: the per-realization spectra are fp64 (the accurate statistics modes).
  NufftSpectrum(vk::Context& ctx, const NufftPlan& plan, int n, int batch, bool spectrum64);
  ~NufftSpectrum();
  NufftSpectrum(const NufftSpectrum&) = delete;
  NufftSpectrum& operator=(const NufftSpectrum&) = delete;

  // Bytes of the largest device buffer one realization needs (one of the fine grids: fixed point or the FFT's).
  static std::uint64_t bytesPerRealization(const NufftPlan& plan);

  // Records the spectra of `count` ≤ batch realizations (points: count·n fixed-point pairs) into `spectrum`,
  // marking the stages spread, convert, fft, deconvolve.
  void record(VkCommandBuffer cmd, const vk::Buffer& points, std::uint32_t count, const vk::Buffer& spectrum,
              vk::GpuTimer& timer);
  // One dispatch of each of our programs (JIT before the timed batches).
  void warmUp(VkCommandBuffer cmd, const vk::Buffer& points, const vk::Buffer& spectrum);
  // Only the spreading of `count` ≤ batch realizations: their fixed-point fine grids, count·nf² cells, read back
  // (for the tests against the CPU twin, spreadCpu).
  std::vector<std::int64_t> spreadGrids(const vk::Buffer& points, std::uint32_t count);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace stochspec
