#version 460
#extension GL_GOOGLE_include_directive : require
#extension GL_EXT_control_flow_attributes : require
// The separable DFT over one sample chunk, for ωy ∈ [−K/2, 0] and ωx ∈ [−K/2, K/2], from tables that hold only
// ω ∈ [−K/2, 0]. Real points make every x phasor Hermitian, X(−ω) = conj X(ω), so with X = a + ib:
//   S(ω, ωy) = Σ X·Y = P + iQ   and   S(−ω, ωy) = Σ conj(X)·Y = P − iQ,   P = Σ a·Y, Q = Σ b·Y.
// Two real × complex multiply–adds (8 flops) give two frequencies where a complex one (8 flops) gives one, and
// the tables are half as long.
// Each lane owns a tile of kRows rows (ωy) × kCols columns (ωx ≤ 0) of the band; tiles of all realizations
// of the batch are numbered consecutively, so only the workgroups past the last tile idle.
//
// The tables are read as storage texel buffers (rgba32ui: 2 fp32 or 1 fp64 phasor per texel), in packs of 32
// bytes (2 texels: 4 fp32 or 2 fp64 phasors). lavapipe (Mesa 22.3) turns every storage-buffer load inside a loop
// into a scalar loop over the SIMD invocations, with a bounds check per invocation; its texel loads fetch one
// 16-byte texel per invocation without that loop, about half the cost (docs/performance.md). The phasor
// stage writes the same memory as storage buffers.
#include "shared.h"
#include "precision.glsl"

// texelPhasor(t, i): phasor i of texel t (bit-exact reinterpretation of the stored words).
#ifdef SS_TABLE64
const uint kTablePack = 2u;
#define texelPhasor(t, i) f64vec2(packDouble2x32((t).xy), packDouble2x32((t).zw))
#else
const uint kTablePack = 4u;
#define texelPhasor(t, i) ((i) == 0u ? uintBitsToFloat((t).xy) : uintBitsToFloat((t).zw))
#endif
const uint kTexelPhasors = kTablePack / 2u;

layout(local_size_x_id = 0) in;
layout(constant_id = 0) const uint kLanes = kOpLanes;
const uint kRows = kOpRows;
layout(constant_id = 1) const uint kCols = kOpCols;  // a multiple of kOpAlign (fp64 takes kOpAlign)
layout(push_constant) uniform Push { OuterProductPush p; };
layout(binding = 0, rgba32ui) uniform readonly uimageBuffer yTable;
layout(binding = 1, rgba32ui) uniform readonly uimageBuffer xTable;
layout(std430, binding = 2) buffer Spectrum { spec2 spectrum[]; };

// dst[0 .. count) = phasors of table row `row` (in packs) from pack `pack0` on, clamped to the row: tiles may
// overhang the grid, and their results are not stored.
#define loadPhasors(dst, count, table, row, pack0)                                     \
  for (uint q = 0u; q < count / kTablePack; ++q) {                                      \
    int t = int(2u * (row + min(pack0 + q, packs - 1u)));                               \
    uvec4 v[2] = {imageLoad(table, t), imageLoad(table, t + 1)};                        \
    for (uint i = 0u; i < kTablePack; ++i)                                              \
      dst[q * kTablePack + i] = texelPhasor(v[i / kTexelPhasors], i % kTexelPhasors);   \
  }

void main() {
  uint lane = (gl_WorkGroupID.y * gl_NumWorkGroups.x + gl_WorkGroupID.x) * kLanes + gl_LocalInvocationID.x;
  uint tilesX = (p.cols + kCols - 1u) / kCols;
  uint tiles = tilesX * ((p.rows + kRows - 1u) / kRows);
  if (lane >= p.realizations * tiles) return;
  uint r = lane / tiles, tile = lane - r * tiles;
  uint row0 = tile / tilesX * kRows, col0 = (tile % tilesX) * kCols;
  uint packs = p.width / kTablePack;  // per table row (the host pads the width to kOpAlign)

  table2 chunkP[kRows][kCols], chunkQ[kRows][kCols];
  for (uint s = 0u; s < kRows; ++s)
    for (uint t = 0u; t < kCols; ++t) chunkP[s][t] = chunkQ[s][t] = table2(0.0);

  for (uint j0 = 0u; j0 < p.samples; j0 += kOpBlock) {
    table2 blockP[kRows][kCols], blockQ[kRows][kCols];
    for (uint s = 0u; s < kRows; ++s)
      for (uint t = 0u; t < kCols; ++t) blockP[s][t] = blockQ[s][t] = table2(0.0);
    for (uint j = j0; j < j0 + kOpBlock; j += kOpUnroll) {
      [[unroll]] for (uint u = 0u; u < kOpUnroll; ++u) {
        uint base = (r * p.samples + j + u) * packs;
        table2 y[kRows], x[kCols];
        loadPhasors(y, kRows, yTable, base, (p.row0 + row0) / kTablePack);
        loadPhasors(x, kCols, xTable, base, col0 / kTablePack);
        for (uint s = 0u; s < kRows; ++s)
          for (uint t = 0u; t < kCols; ++t) {
            blockP[s][t] += x[t].x * y[s];
            blockQ[s][t] += x[t].y * y[s];
          }
      }
    }
    for (uint s = 0u; s < kRows; ++s)
      for (uint t = 0u; t < kCols; ++t) chunkP[s][t] += blockP[s][t], chunkQ[s][t] += blockQ[s][t];
  }

  uint outCols = 2u * p.cols - 1u;  // ωx ∈ [−K/2, K/2]: column c is ωx = c − K/2
  for (uint s = 0u; s < kRows; ++s) {
    uint row = row0 + s;
    for (uint t = 0u; t < kCols; ++t) {
      uint col = col0 + t;
      if (row < p.rows && col < p.cols) {
        spec2 P = spec2(chunkP[s][t]), Q = spec2(chunkQ[s][t]);
        uint i = (r * p.rows + row) * outCols;
        spec2 plus = spec2(P.x - Q.y, P.y + Q.x) / spec_t(p.n), minus = spec2(P.x + Q.y, P.y - Q.x) / spec_t(p.n);
        uint c = i + col, m = i + outCols - 1u - col;  // ω and −ω (the same column at ω = 0)
        spectrum[c] = p.accumulate != 0u ? spectrum[c] + plus : plus;
        if (m != c) spectrum[m] = p.accumulate != 0u ? spectrum[m] + minus : minus;
      }
    }
  }
}
