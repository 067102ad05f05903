#version 460
#extension GL_GOOGLE_include_directive : require
// Welford update, in fp64 and in realization order, of the per-frequency state (mean.re, mean.im, m2.re,
// m2.im) with a batch of spectra. The order is fixed, so results do not depend on batching; m2 only grows
// by d·(x − mean'), a product of two same-signed terms, so the variance can never come out negative.
#extension GL_EXT_shader_explicit_arithmetic_types_float64 : require
#include "shared.h"

layout(local_size_x_id = 0) in;
layout(constant_id = 0) const uint kGroup = kAccumulateGroup;
layout(push_constant) uniform Push { AccumulatePush p; };
layout(std430, binding = 0) readonly buffer Spectrum { f64vec2 spectrum[]; };
layout(std430, binding = 1) buffer State { f64vec4 state[]; };

void main() {
  uint e = gl_GlobalInvocationID.x;
  if (e >= p.elements) return;
  f64vec4 st = state[e];
  precise f64vec2 mean = st.xy;
  precise f64vec2 m2 = st.zw;
  for (uint r = 0u; r < p.realizations; ++r) {
    precise f64vec2 x = spectrum[r * p.elements + e];
    precise f64vec2 d = x - mean;
    mean += d / double(p.count + r + 1u);
    m2 += d * (x - mean);
  }
  state[e] = f64vec4(mean, m2);
}
