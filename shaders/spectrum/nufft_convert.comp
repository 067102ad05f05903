#version 460
#extension GL_GOOGLE_include_directive : require
#extension GL_EXT_shader_explicit_arithmetic_types_int64 : require
// The spread fixed-point grid → the real fine grid the FFT transforms, in rows of nf + 2 reals (the room the real
// to complex pass writes its nf/2 + 1 complex values into), and the fixed-point grid back to 0 for the next batch.
// SS_NUFFT64: fp64 fine grid (else fp32).
#include "shared.h"

#ifdef SS_NUFFT64
#extension GL_EXT_shader_explicit_arithmetic_types_float64 : require
#define real double
#define real2 dvec2
#else
#define real float
#define real2 vec2
#endif

layout(local_size_x_id = 0) in;
layout(constant_id = 0) const uint kGroup = kNufftGroup;
layout(push_constant) uniform Push { NufftConvertPush p; };
// Two cells per invocation (nf is even): llvmpipe loops over the invocations for every buffer access, so one
// 16-byte load and one 8- or 16-byte store do the work of two each.
layout(std430, binding = 0) buffer Grid { i64vec2 grid[]; };
layout(std430, binding = 1) writeonly buffer Fine { real2 fine[]; };

void main() {
  uint x = gl_WorkGroupID.x * kGroup + gl_LocalInvocationID.x;  // a pair of cells
  if (x >= p.fine / 2u) return;
  uint row = gl_WorkGroupID.z * gl_NumWorkGroups.y + gl_WorkGroupID.y, e = row * (p.fine / 2u) + x;  // of the band
  // int64 → fp64 rounds once (cells hold below 2⁶³); the power-of-two scale is exact.
  i64vec2 q = grid[e];
  fine[row * (p.fine / 2u + 1u) + x] = real2(ldexp(dvec2(q), ivec2(-p.scaleBits)));
  grid[e] = i64vec2(0L);
}
