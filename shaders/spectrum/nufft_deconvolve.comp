#version 460
#extension GL_GOOGLE_include_directive : require
// Deconvolution: the direct path's layout S[r][row][c] (ωy = row − K/2 ∈ [−K/2, 0], ωx = c − K/2 ∈ [−K/2, K/2])
// from the transformed columns F[r][ωy mod nf][ωx], ωx ∈ [0, K/2] (the fine grid is real, so F(−ωx, ωy) =
// conj F(ωx, −ωy)), times 1/(N·φ̂(ωx)) and 1/φ̂(ωy) computed on the host in fp64 (NufftDeconvolvePush). Then
// accumulate.comp as for the direct path.
// SS_NUFFT64: fp64 fine grid and corrections (else fp32); SS_SPECTRUM64: fp64 spectra.
#include "shared.h"
#include "precision.glsl"

#ifdef SS_NUFFT64
#extension GL_EXT_shader_explicit_arithmetic_types_float64 : require
#define real double
#define real2 f64vec2
#else
#define real float
#define real2 vec2
#endif

layout(local_size_x_id = 0) in;
layout(constant_id = 0) const uint kGroup = kNufftGroup;
layout(push_constant) uniform Push { NufftDeconvolvePush p; };
// The columns' storage segments (kNufftSegments; the host binds the first in place of absent ones).
layout(std430, binding = 0) readonly buffer Columns0 { real2 columns0[]; };
layout(std430, binding = 1) readonly buffer Columns1 { real2 columns1[]; };
layout(std430, binding = 2) readonly buffer Columns2 { real2 columns2[]; };
layout(std430, binding = 3) readonly buffer Columns3 { real2 columns3[]; };
layout(std430, binding = 4) readonly buffer Correction { real corr[]; };
layout(std430, binding = 5) writeonly buffer Spectrum { spec2 spectrum[]; };

// Element x of row `row` (counted over the batch) of the columns: a workgroup reads at most two rows.
real2 column(uint row, uint x) {
  if (row < p.segmentRows) return columns0[row * p.pitch + x];
  row -= p.segmentRows;
  if (row < p.segmentRows) return columns1[row * p.pitch + x];
  row -= p.segmentRows;
  if (row < p.segmentRows) return columns2[row * p.pitch + x];
  return columns3[(row - p.segmentRows) * p.pitch + x];
}

void main() {
  uint c = gl_WorkGroupID.x * kGroup + gl_LocalInvocationID.x, cols = 2u * p.halfK + 1u;
  if (c >= cols) return;
  uint r = gl_WorkGroupID.z, row = gl_WorkGroupID.y;  // of the band
  int wy = int(p.row0 + row) - int(p.halfK), wx = int(c) - int(p.halfK);
  // ωx < 0: the mirror (−ωx, −ωy), conjugated; −ωy ∈ [0, K/2] is row −ωy of the FFT, ωy ≤ 0 row nf + ωy (mod nf).
  uint fy = wx < 0 ? uint(-wy) : (wy == 0 ? 0u : uint(int(p.fine) + wy));
  real2 f = column(r * p.fine + fy, uint(abs(wx)));  // buffers stay below 2³² elements
  if (wx < 0) f.y = -f.y;
  precise real scale = corr[abs(wx)] * corr[p.halfK + 1u + uint(abs(wy))];
  precise real2 s = f * scale;
  spectrum[(r * gl_NumWorkGroups.y + row) * cols + c] = spec2(s);
}
