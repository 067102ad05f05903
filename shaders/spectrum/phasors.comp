#version 460
#extension GL_GOOGLE_include_directive : require
// Per-sample 1D phasor tables: rowX[f] = exp(−2πi ω_f x_j), rowY[f] = exp(−2πi ω_f y_j), ω_f = f + freq0.
// The separable spectrum then needs no trigonometry in its inner loop.
#include "shared.h"
#include "phase.glsl"

layout(local_size_x_id = 0) in;
layout(constant_id = 0) const uint kGroup = kPhasorGroup;
layout(push_constant) uniform Push { PhasorPush p; };
layout(std430, binding = 0) readonly buffer Points { uvec2 points[]; };
layout(std430, binding = 1) writeonly buffer TableX { vec2 tableX[]; };
layout(std430, binding = 2) writeonly buffer TableY { vec2 tableY[]; };

void main() {
  uint f = gl_GlobalInvocationID.x;
  uint row = gl_WorkGroupID.y + gl_WorkGroupID.z * gl_NumWorkGroups.y;  // row = r·samples + i
  if (f >= p.width || row >= p.realizations * p.samples) return;
  uint r = row / p.samples;
  uvec2 u = points[r * p.n + p.sample0 + (row - r * p.samples)];
  uint w = uint(int(f) + p.freq0);  // two's complement: w·u wraps to ω·u mod 2³²
  tableX[row * p.width + f] = phasor(w * u.x);
  tableY[row * p.width + f] = phasor(w * u.y);
}
