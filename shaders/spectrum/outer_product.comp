#version 460
#extension GL_GOOGLE_include_directive : require
#extension GL_EXT_shader_explicit_arithmetic_types_int64 : require
// S[row][col] (+)= (1/N) Σ_j R_j(row)·C_j(col) over one sample chunk: the separable DFT as a complex
// outer-product sum. A workgroup owns kOpRows rows × (lanes·kOpCols) columns; each lane owns kOpCols adjacent
// columns.
//
// The tables are read as storage texel buffers (rgba32ui: 2 fp32 or 1 fp64 phasor per texel), in packs of 32
// bytes (2 texels: 4 fp32 or 2 fp64 phasors). lavapipe (Mesa 22.3) turns every storage-buffer load inside a loop
// into a scalar loop over the SIMD invocations, with a bounds check per invocation, even where the address is
// uniform (rows here); its texel loads fetch one 16-byte texel per invocation without that loop, about half the
// cost (README, "Measured speed"). The phasor stage writes the same memory as storage buffers.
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
layout(push_constant) uniform Push { OuterProductPush p; };
layout(binding = 0, rgba32ui) uniform readonly uimageBuffer rowTable;
layout(binding = 1, rgba32ui) uniform readonly uimageBuffer colTable;
layout(std430, binding = 2) buffer Spectrum { spec2 spectrum[]; };

void main() {
  uint lane = gl_LocalInvocationID.x;
  uint row0 = gl_WorkGroupID.y * kOpRows;
  // Columns are counted from the pack boundary p.colSkip columns before the region's first column.
  uint col0 = (gl_WorkGroupID.x * kLanes + lane) * kOpCols;
  uint r = gl_WorkGroupID.z;
  uint packs = p.width / kTablePack;  // per table row (the host pads the width to kOpAlign)
  uint rowPack0 = (p.rowStart + row0) / kTablePack, colPack0 = (p.colStart - p.colSkip + col0) / kTablePack;

  table2 chunk[kOpRows][kOpCols];
  for (uint s = 0u; s < kOpRows; ++s)
    for (uint t = 0u; t < kOpCols; ++t) chunk[s][t] = table2(0.0);

  for (uint j0 = 0u; j0 < p.samples; j0 += kOpBlock) {
    table2 block[kOpRows][kOpCols];
    for (uint s = 0u; s < kOpRows; ++s)
      for (uint t = 0u; t < kOpCols; ++t) block[s][t] = table2(0.0);
    uint j1 = min(j0 + kOpBlock, p.samples);
    for (uint j = j0; j < j1; ++j) {
      uint base = (r * p.samples + j) * packs;
      // Tiles may overhang the grid: clamped reads stay inside the table, and their results are not stored.
      table2 b[kOpRows], c[kOpCols];
      for (uint q = 0u; q < kOpRows / kTablePack; ++q) {
        int t = int(2u * (base + min(rowPack0 + q, packs - 1u)));
        uvec4 v[2] = {imageLoad(rowTable, t), imageLoad(rowTable, t + 1)};
        for (uint i = 0u; i < kTablePack; ++i)
          b[q * kTablePack + i] = texelPhasor(v[i / kTexelPhasors], i % kTexelPhasors);
      }
      for (uint q = 0u; q < kOpCols / kTablePack; ++q) {
        int t = int(2u * (base + min(colPack0 + q, packs - 1u)));
        uvec4 v[2] = {imageLoad(colTable, t), imageLoad(colTable, t + 1)};
        for (uint i = 0u; i < kTablePack; ++i)
          c[q * kTablePack + i] = texelPhasor(v[i / kTexelPhasors], i % kTexelPhasors);
      }
      for (uint s = 0u; s < kOpRows; ++s)
        for (uint t = 0u; t < kOpCols; ++t)
          block[s][t] += table2(b[s].x * c[t].x - b[s].y * c[t].y, b[s].x * c[t].y + b[s].y * c[t].x);
    }
    for (uint s = 0u; s < kOpRows; ++s)
      for (uint t = 0u; t < kOpCols; ++t) chunk[s][t] += block[s][t];
  }

  for (uint s = 0u; s < kOpRows; ++s) {
    uint row = row0 + s;
    for (uint t = 0u; t < kOpCols; ++t) {
      uint col = col0 + t - p.colSkip;  // wraps to a huge value left of the region
      if (row < p.rows && col < p.cols) {
        uint i = (r * p.rows + row) * p.cols + col;
        spec2 value = spec2(chunk[s][t]) / spec_t(p.n);
        spectrum[i] = p.accumulate != 0u ? spectrum[i] + value : value;
      }
    }
  }
}
