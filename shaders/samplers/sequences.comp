#version 460
#extension GL_GOOGLE_include_directive : require
// Index-based strategies for any N: scrambled Sobol, Halton and Hammersley, and Latin hypercube.
// Each realization draws fresh scrambling seeds from the counter-based generator. CPU twin:
// host/samplers/cpu_samplers.cpp.
#extension GL_EXT_shader_explicit_arithmetic_types_int64 : require
#include "shared.h"
#include "rng.glsl"
#include "owen.glsl"

layout(local_size_x_id = 0) in;
layout(constant_id = 0) const uint kGroup = kSamplerGroup;
layout(push_constant) uniform Push { SamplerPush p; };
layout(std430, binding = 0) writeonly buffer Points { uvec2 points[]; };

// The second Sobol dimension (primitive polynomial x + 1): direction numbers v_{k+1} = v_k ^ (v_k >> 1).
uint sobol2(uint i) {
  uint v = 1u << 31, r = 0u;
  for (; i != 0u; i >>= 1, v ^= v >> 1)
    if ((i & 1u) != 0u) r ^= v;
  return r;
}

// Owen-scrambled radical inverse of i in base 3, as fixed point floor(x·2³²).
uint halton3(uint i, uint seed) {
  uint rest = i, prefix = 0u, numerator = 0u;
  for (uint d = 0u; d < kBase3Digits; ++d) {
    uint digit = rest % 3u;
    rest /= 3u;
    numerator = numerator * 3u + permute3(digit, pcg4d(uvec4(seed, d, prefix, 3u)).x % 6u);
    prefix = prefix * 3u + digit;
  }
  return uint((uint64_t(numerator) << 32) / 3486784401ul);  // 3²⁰
}

// A pseudo-random permutation of [0, l) (Kensler 2013, "Correlated Multi-Jittered Sampling"): a hash
// bijection on the next power of two, cycle-walked into range.
uint permute(uint i, uint l, uint seed) {
  uint w = l - 1u;
  w |= w >> 1; w |= w >> 2; w |= w >> 4; w |= w >> 8; w |= w >> 16;
  do {
    i ^= seed; i *= 0xe170893du; i ^= seed >> 16; i ^= (i & w) >> 4; i ^= seed >> 8; i *= 0x0929eb3fu;
    i ^= seed >> 23; i ^= (i & w) >> 1; i *= 1u | seed >> 27; i *= 0x6935fa69u; i ^= (i & w) >> 11;
    i *= 0x74dcb303u; i ^= (i & w) >> 2; i *= 0x9e501cc3u; i ^= (i & w) >> 2; i *= 0xc860a3dfu;
    i &= w; i ^= i >> 5;
  } while (i >= l);
  return (i + seed) % l;
}

uint inStratum(uint i, uint t, uint strata) { return uint(((uint64_t(i) << 32) | uint64_t(t)) / uint64_t(strata)); }

void main() {
  uint j = gl_GlobalInvocationID.x;
  uint r = gl_GlobalInvocationID.y;
  if (j >= p.n) return;
  uvec4 seeds = randomWords(p.seed, p.realization0 + r, kRealizationDraw, 1u);
  uvec2 u;
  if (p.family == kSeqSobolOwen) {
    u = uvec2(owenBase2(bitfieldReverse(j), seeds.x), owenBase2(sobol2(j), seeds.y));
  } else if (p.family == kSeqHalton) {
    u = uvec2(owenBase2(bitfieldReverse(j), seeds.x), halton3(j, seeds.y));
  } else if (p.family == kSeqHammersley) {
    u = uvec2(owenBase2(uint((uint64_t(j) << 32) / uint64_t(p.n)), seeds.x), owenBase2(bitfieldReverse(j), seeds.y));
  } else {  // kSeqLhs
    uvec2 t = randomWords(p.seed, p.realization0 + r, j, 0u).xy;
    u = uvec2(inStratum(j, t.x, p.n), inStratum(permute(j, p.n, seeds.z), t.y, p.n));
  }
  points[r * p.n + j] = u;
}
