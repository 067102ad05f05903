#version 460
#extension GL_GOOGLE_include_directive : require
// Grid-based strategies on a k×k grid (n = k²); sample j sits in column j mod k, row j / k.
// Coordinates are fixed point (u = x·2³²): stratum arithmetic is exact in 64-bit integers, and adding a
// signed offset modulo 2³² is the toroidal wrap.
#extension GL_EXT_shader_explicit_arithmetic_types_int64 : require
#include "shared.h"
#include "rng.glsl"
#include "phase.glsl"

layout(local_size_x_id = 0) in;
layout(constant_id = 0) const uint kGroup = kSamplerGroup;
layout(push_constant) uniform Push { SamplerPush p; };
layout(std430, binding = 0) writeonly buffer Points { uvec2 points[]; };

// floor((i + t·2⁻³²)/k · 2³²): a point at fraction t of stratum i.
uint inStratum(uint i, uint t) { return uint(((uint64_t(i) << 32) | uint64_t(t)) / uint64_t(p.k)); }

// floor((i + ½)/k · 2³²): the centre of stratum i.
uint centre(uint i) { return uint((uint64_t(2u * i + 1u) << 31) / uint64_t(p.k)); }

// Offset d (in units of the unit square) rounded to fixed point and added modulo one turn.
uint wrapAdd(uint u, float d) { return uint(int64_t(u) + int64_t(roundEven(d * 4294967296.0))); }

void main() {
  uint j = gl_GlobalInvocationID.x;
  uint r = gl_GlobalInvocationID.y;
  if (j >= p.n) return;
  uvec2 cell = uvec2(j % p.k, j / p.k);
  uint realization = p.realization0 + r;
  uvec2 u;
  if (p.family == kStratGrid) {
    u = uvec2(centre(cell.x), centre(cell.y));
  } else if (p.family == kStratUJitter) {
    uvec2 t = randomWords(p.seed, realization, kRealizationDraw, 0u).xy;
    u = uvec2(inStratum(cell.x, t.x), inStratum(cell.y, t.y));
  } else if (p.family == kStratJitter) {
    uvec2 t = randomWords(p.seed, realization, j, 0u).xy;
    u = uvec2(inStratum(cell.x, t.x), inStratum(cell.y, t.y));
  } else {  // kStratGJitter: Box–Muller, the angle taken as an exact phase
    uvec2 w = randomWords(p.seed, realization, j, 0u).xy;
    float radius = sqrt(-2.0 * log((float(w.x) + 0.5) * 2.3283064365386963e-10));
    vec2 g = radius * cosSinTurns(w.y);
    vec2 d = g * (p.sigma / float(p.k));
    u = uvec2(wrapAdd(centre(cell.x), d.x), wrapAdd(centre(cell.y), d.y));
  }
  points[r * p.n + j] = u;
}
