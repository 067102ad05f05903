// VkFFT (Debian libvkfft-dev, Vulkan backend) behind one small interface: the batched forward 2D FFT of a real
// nf×nf fine grid per realization (fp32 or fp64), pruned to the frequencies the crop keeps. The only file that
// includes vkFFT.h (the corrected copy cmake/vkfft.cmake writes into the build tree).
#pragma once

#include <vulkan/vulkan.h>

#include <cstdint>
#include <memory>
#include <vector>

#include "vk/context.h"

namespace stochspec {

// Two passes, so that the second transforms only the columns the crop keeps:
//   rows:    in place on `rows`, per realization `bandRows` rows of nf + 2 reals holding the real grid → as
//            many rows of nf/2 + 1 complex values F(ωx ∈ [0, nf/2], y) (real to complex along x); a grid over the
//            storage-buffer range is transformed band by band (bandRows < nf), all bands through this buffer;
//   columns: into `columns`, per realization nf rows of columnPitch(K/2) complex values → F(ωx, ωy) for
//            ωx ∈ [0, K/2] (and up to the pitch, unused), ωy ∈ [0, nf) (complex along y). With one band and one
//            segment (columnsReadRows) it reads the rows out of place, at their own stride; else in place, from
//            what nufft_crop.comp copied of the rows (ωx ∈ [0, K/2], then zeros), band by band.
//            The columns may lie in several storage buffers of equal size (VkFFT's multi-buffer sequence).
// At nf = 2K that is about 3/8 of a whole complex 2D FFT's work.
class FineFft {
 public:
  // Plans both passes (VkFFT compiles its shaders with glslang here). Throws Error(Exit::noDevice) on failure.
  FineFft(vk::Context& ctx, VkBuffer rows, std::uint64_t rowBytes, const std::vector<VkBuffer>& columns,
          std::uint64_t columnSegmentBytes, int fine, int bandRows, int halfK, int batch, bool fp64);
  ~FineFft();
  FineFft(const FineFft&) = delete;
  FineFft& operator=(const FineFft&) = delete;
  // Each records its pass, F[k] = Σ f[i] exp(−2πi k·i/nf), for every realization of the batch.
  void recordRows(VkCommandBuffer cmd);
  void recordColumns(VkCommandBuffer cmd);
  // Whether the columns' pass reads the rows itself (no crop between the passes).
  bool columnsReadRows() const;

  // The columns' row length: the least 7-smooth number ≥ K/2 + 1. VkFFT plans an axis whose length has a prime
  // factor above 13 with Bluestein's algorithm even when the axis is omitted, and then binds a buffer it never
  // made (K/2 + 1 = 257 at K = 512).
  static int columnPitch(int halfK);
  // Bytes per realization of the two buffers (rows: of `rows` rows).
  static std::uint64_t rowBytes(int fine, int rows, bool fp64);
  static std::uint64_t columnBytes(int fine, int halfK, bool fp64);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace stochspec
