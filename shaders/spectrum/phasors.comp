#version 460
#extension GL_GOOGLE_include_directive : require
// Per-sample 1D phasor tables: tableX[f] = exp(−2πi ω_f x_j), tableY[f] = exp(−2πi ω_f y_j), ω_f = f + freq0,
// for ω ≤ 0 only (the outer product gets ω > 0 by conjugation). The separable spectrum then needs no
// trigonometry in its inner loop.
#include "shared.h"
#include "precision.glsl"
#include "phase.glsl"

#ifdef SS_TABLE64
#define table4 f64vec4
#else
#define table4 vec4
#endif

layout(local_size_x_id = 0) in;
layout(constant_id = 0) const uint kGroup = kPhasorGroup;
layout(push_constant) uniform Push { PhasorPush p; };
layout(std430, binding = 0) readonly buffer Points { uvec2 points[]; };
layout(std430, binding = 1) writeonly buffer TableX { table4 tableX[]; };
layout(std430, binding = 2) writeonly buffer TableY { table4 tableY[]; };

// exp(−2πi ω·u·2⁻³²) for both coordinates of u: (x phasor, y phasor).
void phasors(int w, uvec2 u, out table2 x, out table2 y) {
#if defined(SS_NAIVE)
  // What accuracy costs: the phase rounded in fp32 (≈1e-4 rad at ω·x ≈ 512) and the driver's sin/cos.
  vec2 theta = -6.2831853071795865 * float(w) * (vec2(u) * 2.3283064365386963e-10);
  x = vec2(cos(theta.x), sin(theta.x));
  y = vec2(cos(theta.y), sin(theta.y));
#elif defined(SS_TABLE64)
  x = phasor64(uint(w) * u.x);  // two's complement: w·u wraps to ω·u mod 2³²
  y = phasor64(uint(w) * u.y);
#else
  x = phasor(uint(w) * u.x);
  y = phasor(uint(w) * u.y);
#endif
}

void main() {
  // One invocation per two adjacent table entries (a lavapipe store costs about the same for 8 or 32 bytes),
  // numbered consecutively (row = r·samples + i), so no workgroup idles because the table width is not a
  // multiple of its size.
  uint e = (gl_WorkGroupID.y * gl_NumWorkGroups.x + gl_WorkGroupID.x) * kGroup + gl_LocalInvocationID.x;
  uint pairs = p.width / 2u;
  if (e >= p.realizations * p.samples * pairs) return;
  uint row = e / pairs, f = 2u * (e - row * pairs);
  uint r = row / p.samples, i = row - r * p.samples;
  uint at = row * pairs + f / 2u;
  if (i >= p.points) {  // padding up to whole blocks of the outer product: adds exactly nothing
    tableX[at] = tableY[at] = table4(0.0);
    return;
  }
  uvec2 u = points[r * p.n + p.sample0 + i];
  table2 x0, y0, x1, y1;
  phasors(int(f) + p.freq0, u, x0, y0);
  phasors(int(f) + p.freq0 + 1, u, x1, y1);
  tableX[at] = table4(x0, x1);
  tableY[at] = table4(y0, y1);
}
