#version 460
#extension GL_GOOGLE_include_directive : require
// Device peak for `stochspec bench`: independent chains of a·b + c on vec4s, enough of them to hide latency.
// 64 flops per iteration per invocation (8 chains × 4 lanes × multiply and add), the same counting as the
// spectrum kernels' multiply–adds (a multiply and an add are 2 flops and 2 instructions here: no contraction).
#include "shared.h"

layout(local_size_x = 64) in;
layout(push_constant) uniform Push { PeakPush p; };
layout(std430, binding = 0) writeonly buffer Sink { vec4 sink[]; };

void main() {
  vec4 b = vec4(0.999, 1.001, 0.998, 1.002) + float(gl_LocalInvocationID.x) * 1e-7;
  vec4 c = vec4(1e-3);
  vec4 a0 = vec4(gl_GlobalInvocationID.x), a1 = a0 + 1.0, a2 = a0 + 2.0, a3 = a0 + 3.0;
  vec4 a4 = a0 + 4.0, a5 = a0 + 5.0, a6 = a0 + 6.0, a7 = a0 + 7.0;
  // Four steps per trip, so the loop's own bookkeeping (a SIMD mask on CPU drivers) is amortized.
  for (uint i = 0u; i < p.iterations; i += 4u) {
    for (uint u = 0u; u < 4u; ++u) {
      a0 = a0 * b + c; a1 = a1 * b + c; a2 = a2 * b + c; a3 = a3 * b + c;
      a4 = a4 * b + c; a5 = a5 * b + c; a6 = a6 * b + c; a7 = a7 * b + c;
    }
  }
  // One store per invocation keeps the chains alive without touching memory in the loop.
  sink[gl_GlobalInvocationID.x] = a0 + a1 + a2 + a3 + a4 + a5 + a6 + a7;
}
