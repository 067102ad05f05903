#version 460
#extension GL_GOOGLE_include_directive : require
// Sorts each realization's points by the tile of the unit square they lie in (a counting sort, shared.h), so that
// the spreading's neighbouring invocations add onto neighbouring cells: in the order a sampler emits them (random
// points: anywhere) every point's w rows are a cache miss. The order within a tile depends on the atomics' order,
// which the fine grid does not (its sums are of integers).
// SS_BIN_COUNT: each point's rank in its tile; SS_BIN_SCAN: the tiles' first slots, the counts back to 0 for
// the next batch, one invocation per realization (at most 2^14 tiles: below lavapipe's cap on loop iterations,
// shared.h); SS_BIN_SCATTER: each point to its slot.
#include "shared.h"

layout(local_size_x_id = 0) in;
layout(constant_id = 0) const uint kGroup = kNufftGroup;
layout(push_constant) uniform Push { NufftBinPush p; };
layout(std430, binding = 0) readonly buffer Points { uvec2 points[]; };
layout(std430, binding = 1) buffer Counts { uint counts[]; };   // per realization and tile
layout(std430, binding = 2) buffer Offsets { uint offsets[]; };  // per realization and tile
layout(std430, binding = 3) buffer Ranks { uint ranks[]; };      // per point
layout(std430, binding = 4) writeonly buffer Sorted { uvec2 sorted[]; };

uint tileOf(uvec2 u) { return ((u.y >> (32u - p.tileBits)) << p.tileBits) | (u.x >> (32u - p.tileBits)); }

void main() {
  uint e = (gl_WorkGroupID.y * gl_NumWorkGroups.x + gl_WorkGroupID.x) * kGroup + gl_LocalInvocationID.x;
  const uint tiles = 1u << (2u * p.tileBits);
#if defined(SS_BIN_SCAN)
  if (e >= p.realizations) return;
  uint first = 0u;
  for (uint t = e * tiles; t < (e + 1u) * tiles; ++t) {
    offsets[t] = first;
    first += counts[t];
    counts[t] = 0u;
  }
#else
  if (e >= p.realizations * p.n) return;
  uint r = e / p.n;
  uvec2 u = points[e];
  uint t = r * tiles + tileOf(u);
#if defined(SS_BIN_COUNT)
  ranks[e] = atomicAdd(counts[t], 1u);
#else
  sorted[r * p.n + offsets[t] + ranks[e]] = u;
#endif
#endif
}
