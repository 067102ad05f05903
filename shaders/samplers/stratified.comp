#version 460
#extension GL_GOOGLE_include_directive : require
// Grid-based strategies on a k×k grid (n = k²), one invocation per point (samplers/stratified_point.glsl).
#extension GL_EXT_shader_explicit_arithmetic_types_int64 : require
#extension GL_EXT_shader_explicit_arithmetic_types_float64 : require
#include "shared.h"
#include "rng.glsl"
#include "fixed_point.glsl"
#include "exact_math.glsl"
#include "stratified_point.glsl"

layout(local_size_x_id = 0) in;
layout(constant_id = 0) const uint kGroup = kSamplerGroup;
layout(push_constant) uniform Push { SamplerPush p; };
layout(std430, binding = 0) writeonly buffer Points { uvec2 points[]; };

void main() {
  uint j = gl_GlobalInvocationID.x;
  uint r = gl_GlobalInvocationID.y;
  if (j >= p.n) return;
  points[r * p.n + j] = stratifiedPoint(p, j, p.realization0 + r);
}
