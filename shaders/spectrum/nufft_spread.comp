#version 460
#extension GL_GOOGLE_include_directive : require
#extension GL_EXT_shader_explicit_arithmetic_types_int64 : require
#extension GL_EXT_shader_atomic_int64 : require
#extension GL_EXT_control_flow_attributes : require
// NUFFT spreading (docs/nufft.md): each point adds its w×w kernel values onto its realization's nf×nf fine
// grid, periodically. The coordinates are fixed point, so the first cell i1 = ceil(t − w/2) and the offset
// s = i1 − (t − w/2) are exact integers, also at the wrap x → 1. The kernel is a piecewise polynomial in s
// (fitted on the host, fp64) evaluated with precise multiplies and adds only, so its values are the CPU
// twin's bit for bit (host/spectrum/nufft.cpp); they are added as int64 fixed point with integer atomics,
// whose sum does not depend on the order: the grid is independent of batching, workgroup size and of the order
// nufft_bin.comp sorts the points into (by tile, so that neighbouring invocations add onto neighbouring cells).
// The width and degree are specialization constants: the loops unroll, kx and ky stay in registers and every
// coefficient's index is a constant.
// SS_NUFFT64: kernel in fp64 (else fp32).
#include "shared.h"

#ifdef SS_NUFFT64
#extension GL_EXT_shader_explicit_arithmetic_types_float64 : require
#include "exact_math.glsl"
#define real double
#define real4 dvec4
// Not the driver's roundEven: llvmpipe's returns an fp64 x above 2²⁴ unrounded unless the CPU has AVX-512, and
// these values reach 2⁶¹ (exact_math.glsl).
#define roundToFixed(x) roundHalfEven(x)
#else
#define real float
#define real4 vec4
#define roundToFixed(x) int64_t(roundEven(x))  // exact on every path: a float above 2²⁴ is an integer
#endif

layout(local_size_x_id = 0) in;
layout(constant_id = 0) const uint kGroup = kNufftGroup;
layout(constant_id = 1) const uint kWidth = 8u;   // w ≤ kNufftMaxWidth
layout(constant_id = 2) const uint kDegree = 8u;  // ≤ kNufftMaxDegree
layout(push_constant) uniform Push { NufftSpreadPush p; };
layout(std430, binding = 0) readonly buffer Points { uvec2 points[]; };
// A uniform buffer, not a storage one: llvmpipe loads a storage buffer lane by lane even at a constant index, which
// made these loads most of the spreading's time; a uniform at a constant index is one load for all lanes.
layout(std140, binding = 1) uniform Coefficients { real4 coef4[kNufftCoefficients / 4u]; };
#define coef(i) coef4[(i) >> 2u][(i) & 3u]
layout(std430, binding = 2) buffer Grid { int64_t grid[]; };

// First cell and the kernel's values at the w cells from it, for one coordinate u·2⁻³².
uint kernelValues(uint u, out real values[kWidth]) {
  // t − w/2 + nf in 32.32 fixed point (t = u·nf·2⁻³² in cells; + nf keeps it positive).
  uint64_t t = uint64_t(u) * uint64_t(p.fine) + (uint64_t(p.fine) << 32) - (uint64_t(kWidth) << 31);
  uint i1 = uint((t + 0xffffffffUL) >> 32);
  uint sFixed = 0u - uint(t & 0xffffffffUL);  // (i1 − t)·2³²
  precise real x = real(sFixed) * real(4.656612873077392578125e-10) - real(1);  // 2s − 1: exact in fp64
  [[unroll]] for (uint j = 0u; j < kWidth; ++j) {
    uint base = j * (kDegree + 1u);
    precise real v = coef(base + kDegree);
    [[unroll]] for (uint m = kDegree; m > 0u; --m) v = v * x + coef(base + m - 1u);
    values[j] = v;
  }
  return i1;
}

void main() {
  uint e = (gl_WorkGroupID.y * gl_NumWorkGroups.x + gl_WorkGroupID.x) * kGroup + gl_LocalInvocationID.x;
  if (e >= p.realizations * p.n) return;
  uint r = e / p.n;
  uvec2 u = points[e];
  real kx[kWidth], ky[kWidth];
  uint y1 = kernelValues(u.y, ky);
  // Rows of the point's support relative to the band (mod nf): the band's are [0, rows).
  uint first = (y1 + p.fine - p.row0) % p.fine;
  if (first >= p.rows && first + kWidth <= p.fine) return;  // none in the band
  uint x1 = kernelValues(u.x, kx);
  uint base = r * p.rows * p.fine;  // the grid buffer stays below 2³² cells (the host checks)
  [[unroll]] for (uint jy = 0u; jy < kWidth; ++jy) {
    uint bandRow = (first + jy) % p.fine;
    if (bandRow >= p.rows) continue;
    uint row = base + bandRow * p.fine;
    uint x = x1 % p.fine;
    [[unroll]] for (uint jx = 0u; jx < kWidth; ++jx) {
      precise real v = ky[jy] * kx[jx];
      int64_t q = roundToFixed(ldexp(v, p.scaleBits));
      if (q != 0L) atomicAdd(grid[row + x], q);
      x = x + 1u == p.fine ? 0u : x + 1u;
    }
  }
}
