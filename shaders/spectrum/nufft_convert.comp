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
#else
#define real float
#endif

layout(local_size_x_id = 0) in;
layout(constant_id = 0) const uint kGroup = kNufftGroup;
layout(push_constant) uniform Push { NufftConvertPush p; };
layout(std430, binding = 0) buffer Grid { int64_t grid[]; };
layout(std430, binding = 1) writeonly buffer Fine { real fine[]; };

void main() {
  uint x = gl_WorkGroupID.x * kGroup + gl_LocalInvocationID.x;
  if (x >= p.fine) return;
  uint row = gl_WorkGroupID.z * gl_NumWorkGroups.y + gl_WorkGroupID.y, e = row * p.fine + x;  // of the band
  // int64 → fp64 rounds once (cells hold below 2⁶³); the power-of-two scale is exact.
  fine[row * (p.fine + 2u) + x] = real(ldexp(double(grid[e]), -p.scaleBits));
  grid[e] = 0L;
}
