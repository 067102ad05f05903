#version 460
#extension GL_GOOGLE_include_directive : require
// Per-sample 1D phasor tables: rowX[f] = exp(−2πi ω_f x_j), rowY[f] = exp(−2πi ω_f y_j), ω_f = f + freq0.
// The separable spectrum then needs no trigonometry in its inner loop.
#include "shared.h"
#include "precision.glsl"
#include "phase.glsl"

layout(local_size_x_id = 0) in;
layout(constant_id = 0) const uint kGroup = kPhasorGroup;
layout(push_constant) uniform Push { PhasorPush p; };
layout(std430, binding = 0) readonly buffer Points { uvec2 points[]; };
layout(std430, binding = 1) writeonly buffer TableX { table2 tableX[]; };
layout(std430, binding = 2) writeonly buffer TableY { table2 tableY[]; };

void main() {
  uint f = gl_GlobalInvocationID.x;
  uint row = gl_WorkGroupID.y + gl_WorkGroupID.z * gl_NumWorkGroups.y;  // row = r·samples + i
  if (f >= p.width || row >= p.realizations * p.samples) return;
  uint r = row / p.samples;
  uvec2 u = points[r * p.n + p.sample0 + (row - r * p.samples)];
#if defined(SS_NAIVE)
  // What accuracy costs: the phase rounded in fp32 (≈1e-4 rad at ω·x ≈ 512) and the driver's sin/cos.
  vec2 x = vec2(u) * 2.3283064365386963e-10;
  vec2 theta = -6.2831853071795865 * float(int(f) + p.freq0) * x;
  tableX[row * p.width + f] = vec2(cos(theta.x), sin(theta.x));
  tableY[row * p.width + f] = vec2(cos(theta.y), sin(theta.y));
#else
  uint w = uint(int(f) + p.freq0);  // two's complement: w·u wraps to ω·u mod 2³²
#if defined(SS_TABLE64)
  tableX[row * p.width + f] = phasor64(w * u.x);
  tableY[row * p.width + f] = phasor64(w * u.y);
#else
  tableX[row * p.width + f] = phasor(w * u.x);
  tableY[row * p.width + f] = phasor(w * u.y);
#endif
#endif
}
