#version 460
#extension GL_GOOGLE_include_directive : require
// Grid-based strategies on a k×k grid (n = k²); sample j sits in column j mod k, row j / k. CPU twin:
// host/samplers/cpu_samplers.cpp.
// Coordinates are fixed point (u = x·2³²): stratum arithmetic is exact in 64-bit integers, and adding a
// signed offset modulo 2³² is the toroidal wrap.
#extension GL_EXT_shader_explicit_arithmetic_types_int64 : require
#extension GL_EXT_shader_explicit_arithmetic_types_float64 : require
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
uint wrapAdd(uint u, double d) { return uint(int64_t(u) + int64_t(roundEven(d * 4294967296.0LF))); }

double unpack(uint lo, uint hi) { return packDouble2x32(uvec2(lo, hi)); }

// Two independent N(0, 1) numbers by Box–Muller, the angle taken as an exact phase (fp32).
vec2 gaussianPair(uvec2 w) {
  float radius = sqrt(-2.0 * log((float(w.x) + 0.5) * 2.3283064365386963e-10));
  return radius * cosSinTurns(w.y);
}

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
  } else if (p.family == kStratGJitter) {
    vec2 g = gaussianPair(randomWords(p.seed, realization, j, 0u).xy);
    double scale = unpack(p.jitterLo, p.jitterHi);
    u = uvec2(wrapAdd(centre(cell.x), double(g.x) * scale), wrapAdd(centre(cell.y), double(g.y) * scale));
  } else if (p.family == kStratBJitter) {
    // Uniform in [−σ/k, σ/k): (2w − 2³²)·2⁻³²·σ/k, exact in fp64 up to the one rounding of the product.
    uvec2 w = randomWords(p.seed, realization, j, 0u).xy;
    double scale = unpack(p.jitterLo, p.jitterHi) * 2.3283064365386963e-10LF;
    double dx = double(int64_t(w.x) * 2l - 4294967296l) * scale;
    double dy = double(int64_t(w.y) * 2l - 4294967296l) * scale;
    u = uvec2(wrapAdd(centre(cell.x), dx), wrapAdd(centre(cell.y), dy));
  } else if (p.family == kStratUGJitter) {
    uvec2 t = randomWords(p.seed, realization, kRealizationDraw, 0u).xy;
    double shift = unpack(p.shiftLo, p.shiftHi) * 2.3283064365386963e-10LF;  // β/k per unit of t·2⁻³²
    vec2 g = gaussianPair(randomWords(p.seed, realization, j, 0u).xy);
    double scale = unpack(p.jitterLo, p.jitterHi);
    u = uvec2(wrapAdd(centre(cell.x), double(t.x) * shift + double(g.x) * scale),
              wrapAdd(centre(cell.y), double(t.y) * shift + double(g.y) * scale));
  } else {  // kStratRotGrid: rotate the centred grid about (½, ½), then shift, all on the torus
    uvec4 t = randomWords(p.seed, realization, kRealizationDraw, 0u);
    vec2 cs = cosSinTurns(t.z);
    double a = (double(cell.x) + 0.5LF) / double(p.k) - 0.5LF, b = (double(cell.y) + 0.5LF) / double(p.k) - 0.5LF;
    u = uvec2(wrapAdd(t.x + 0x80000000u, double(cs.x) * a - double(cs.y) * b),
              wrapAdd(t.y + 0x80000000u, double(cs.y) * a + double(cs.x) * b));
  }
  points[r * p.n + j] = u;
}
