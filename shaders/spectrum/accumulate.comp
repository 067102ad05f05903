#version 460
#extension GL_GOOGLE_include_directive : require
// Welford update, in realization order (fp64 or fp32 by precision variant), of the per-frequency state (mean.re, mean.im, m2.re,
// m2.im) with a batch of spectra. The order is fixed, so results do not depend on batching; m2 only grows
// by d·(x − mean'), a product of two same-signed terms, so the variance can never come out negative.
#include "shared.h"
#include "precision.glsl"

layout(local_size_x_id = 0) in;
layout(constant_id = 0) const uint kGroup = kAccumulateGroup;
layout(push_constant) uniform Push { AccumulatePush p; };
layout(std430, binding = 0) readonly buffer Spectrum { spec2 spectrum[]; };
layout(std430, binding = 1) buffer State { spec4 state[]; };

void main() {
  uint e = (gl_WorkGroupID.y * gl_NumWorkGroups.x + gl_WorkGroupID.x) * kGroup + gl_LocalInvocationID.x;
  if (e >= p.elements) return;
  spec4 st = state[e];
  precise spec2 mean = st.xy;
  precise spec2 m2 = st.zw;
  for (uint r = 0u; r < p.realizations; ++r) {
    precise spec2 x = spectrum[r * p.elements + e];
    precise spec2 d = x - mean;
    mean += d / spec_t(p.count + r + 1u);
    m2 += d * (x - mean);
  }
  state[e] = spec4(mean, m2);
}
