#version 460
#extension GL_GOOGLE_include_directive : require
// Deconvolution and crop: the direct path's layout S[r][row][c] (ωy = row − K/2 ∈ [−K/2, 0], ωx = c − K/2 ∈
// [−K/2, K/2]) from the transformed fine grid F[r][ωy mod nf][ωx mod nf], times 1/(N·φ̂(ωx)) and 1/φ̂(ωy)
// computed on the host in fp64 (NufftDeconvolvePush). Then accumulate.comp as for the direct path.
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
layout(std430, binding = 0) readonly buffer Fine { real2 fine[]; };
layout(std430, binding = 1) readonly buffer Correction { real corr[]; };
layout(std430, binding = 2) writeonly buffer Spectrum { spec2 spectrum[]; };

void main() {
  uint e = (gl_WorkGroupID.y * gl_NumWorkGroups.x + gl_WorkGroupID.x) * kGroup + gl_LocalInvocationID.x;
  if (e >= p.realizations * p.elements) return;
  uint r = e / p.elements, i = e - r * p.elements;
  uint cols = 2u * p.halfK + 1u;
  uint row = i / cols, c = i - row * cols;
  int wy = int(row) - int(p.halfK), wx = int(c) - int(p.halfK);
  uint fy = uint(wy + int(p.fine)) % p.fine, fx = uint(wx + int(p.fine)) % p.fine;
  real2 f = fine[(r * p.fine + fy) * p.fine + fx];  // buffers stay below 2³² elements
  precise real scale = corr[abs(wx)] * corr[p.halfK + 1u + uint(abs(wy))];
  precise real2 s = f * scale;
  spectrum[e] = spec2(s);
}
