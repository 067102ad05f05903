#version 460
#extension GL_GOOGLE_include_directive : require
// Index-based strategies for any N (scrambled Sobol, Halton, Hammersley, Latin hypercube): dimensions 0 and 1
// of samplers/sequence_point.glsl, one invocation per point.
#extension GL_EXT_shader_explicit_arithmetic_types_int64 : require
#include "shared.h"
#include "rng.glsl"
#include "fixed_point.glsl"
#include "owen.glsl"
#include "sequence_point.glsl"

layout(local_size_x_id = 0) in;
layout(constant_id = 0) const uint kGroup = kSamplerGroup;
layout(push_constant) uniform Push { SamplerPush p; };
layout(std430, binding = 0) writeonly buffer Points { uvec2 points[]; };

void main() {
  uint j = gl_GlobalInvocationID.x;
  uint r = gl_GlobalInvocationID.y;
  if (j >= p.n) return;
  points[r * p.n + j] = uvec2(sequenceCoord(p, j, r + p.realization0, 0u), sequenceCoord(p, j, r + p.realization0, 1u));
}
