#version 460
#extension GL_GOOGLE_include_directive : require
// random: independent uniform points; the 32 random bits are the fixed-point coordinate itself.
#include "shared.h"
#include "rng.glsl"

layout(local_size_x_id = 0) in;
layout(constant_id = 0) const uint kGroup = kSamplerGroup;
layout(push_constant) uniform Push { SamplerPush p; };
layout(std430, binding = 0) writeonly buffer Points { uvec2 points[]; };

void main() {
  uint j = gl_GlobalInvocationID.x;
  uint r = gl_GlobalInvocationID.y;
  if (j >= p.n) return;
  points[r * p.n + j] = p.family == kFamilyRandom ? randomWords(p.seed, p.realization0 + r, j, 0u).xy
                                                  : uvec2(kUnknownFamilyWord);
}
