#version 460
#extension GL_GOOGLE_include_directive : require
#extension GL_EXT_shader_explicit_arithmetic_types_int64 : require
// The spread fixed-point grid → the complex fine grid the FFT transforms (imaginary part 0), and the fixed-point
// grid back to 0 for the next batch. SS_NUFFT64: fp64 fine grid (else fp32).
#include "shared.h"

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
layout(push_constant) uniform Push { NufftConvertPush p; };
layout(std430, binding = 0) buffer Grid { int64_t grid[]; };
layout(std430, binding = 1) writeonly buffer Fine { real2 fine[]; };

void main() {
  uint e = (gl_WorkGroupID.y * gl_NumWorkGroups.x + gl_WorkGroupID.x) * kGroup + gl_LocalInvocationID.x;
  if (e >= p.cells) return;
  // int64 → fp64 rounds once (cells hold below 2⁶³); the power-of-two scale is exact.
  fine[e] = real2(real(ldexp(double(grid[e]), -p.scaleBits)), real(0));
  grid[e] = 0L;
}
