#version 460
#extension GL_GOOGLE_include_directive : require
// Between the FFT's two passes: of each row's nf/2 + 1 frequencies ωx ∈ [0, nf/2] keep the K/2 + 1 the crop
// needs, so that the pass along y transforms K/2 + 1 columns instead of nf/2 + 1 (a quarter of a whole complex
// FFT's second pass at nf = 2K). SS_NUFFT64: fp64 (else fp32).
#include "shared.h"

#ifdef SS_NUFFT64
#extension GL_EXT_shader_explicit_arithmetic_types_float64 : require
#define real2 f64vec2
#else
#define real2 vec2
#endif

layout(local_size_x_id = 0) in;
layout(constant_id = 0) const uint kGroup = kNufftGroup;
layout(push_constant) uniform Push { NufftCropPush p; };
layout(std430, binding = 0) readonly buffer Rows { real2 rows[]; };
layout(std430, binding = 1) writeonly buffer Columns { real2 columns[]; };

void main() {
  uint c = gl_WorkGroupID.x * kGroup + gl_LocalInvocationID.x;
  if (c >= p.pitch) return;
  uint row = gl_WorkGroupID.z * gl_NumWorkGroups.y + gl_WorkGroupID.y;  // of the band
  uint column = gl_WorkGroupID.z * p.fine + p.row0 + gl_WorkGroupID.y;
  columns[column * p.pitch + c] = c <= p.halfK ? rows[row * (p.fine / 2u + 1u) + c] : real2(0);
}
