// The NUFFT path on the device (docs/nufft.md): sort the points by tile → spread (int64 fixed-point atomics) → convert
// → batched 2D FFT (VkFFT) → deconvolve and crop into the direct path's per-realization spectrum layout, which
// accumulate.comp then adds to the Welford state as for the direct path.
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
  NufftSpectrum(vk::Context& ctx, const NufftPlan& plan, const NufftLayout& layout, int n, int batch, bool spectrum64);
  ~NufftSpectrum();
  NufftSpectrum(const NufftSpectrum&) = delete;
  NufftSpectrum& operator=(const NufftSpectrum&) = delete;

  // Bytes of the largest device buffer one realization needs without bands (a fine grid: fixed point or the FFT's).
  static std::uint64_t bytesPerRealization(const NufftPlan& plan);
  // The batch for M realizations at most `most` per submission: as many submissions as `most` needs, as even as
  // they go. VkFFT transforms the whole batch whatever its count, so M = 4 at 3 per submission runs 2 and 2, not
  // 3 and 1, whose FFTs would do the work of 6.
  static std::uint32_t evenBatch(std::uint64_t realizations, std::uint32_t most);
  // The fewest bands and segments whose buffers each fit `range` bytes for one realization; throws
  // Error(Exit::usage) if none does.
  static NufftLayout bandedLayout(const NufftPlan& plan, std::uint64_t range);

  // Records the spreading and the FFT of `count` ≤ batch realizations (points: count·n fixed-point pairs), marking
  // the stages spread, convert, fft.
  void record(VkCommandBuffer cmd, const vk::Buffer& points, std::uint32_t count, vk::GpuTimer& timer);
  // Then the spectra of rows [row0, row0 + rows) of the K/2 + 1 (a band of the grid, as the direct path's) into
  // `spectrum`, marking the stage deconvolve.
  void recordDeconvolve(VkCommandBuffer cmd, std::uint32_t count, std::uint32_t row0, std::uint32_t rows,
                        const vk::Buffer& spectrum, vk::GpuTimer& timer);
  const NufftLayout& layout() const;
  // Timer marks one record() writes (recordDeconvolve: one).
  std::uint32_t marks() const;
  // One dispatch of each of our programs (JIT before the timed batches).
  void warmUp(VkCommandBuffer cmd, const vk::Buffer& points, const vk::Buffer& spectrum);
  // Only the sort of `count` ≤ batch realizations' points by tile (nufft_bin.comp), read back as (x, y) pairs
  // (for the tests against nufftTile).
  std::vector<std::uint32_t> sortPoints(const vk::Buffer& points, std::uint32_t count);
  // Only the spreading of `count` ≤ batch realizations: their fixed-point fine grids, count·nf² cells, read back
  // (for the tests against the CPU twin, spreadCpu). Without bands only.
  std::vector<std::int64_t> spreadGrids(const vk::Buffer& points, std::uint32_t count);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace stochspec
