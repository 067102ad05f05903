#version 460
#extension GL_GOOGLE_include_directive : require
// S[row][col] (+)= (1/N) Σ_j R_j(row)·C_j(col) over one sample chunk: the separable DFT as a complex
// outer-product sum. A workgroup owns kOpRows rows × (lanes·kOpCols) columns. Row phasors are the same for
// the whole workgroup (uniform loads, broadcast on SIMD CPUs); column phasors are contiguous across lanes.
#include "shared.h"
#include "precision.glsl"

layout(local_size_x_id = 0) in;
layout(constant_id = 0) const uint kLanes = kOpLanes;
layout(push_constant) uniform Push { OuterProductPush p; };
layout(std430, binding = 0) readonly buffer RowTable { table2 rowTable[]; };
layout(std430, binding = 1) readonly buffer ColTable { table2 colTable[]; };
layout(std430, binding = 2) buffer Spectrum { spec2 spectrum[]; };

void main() {
  uint lane = gl_LocalInvocationID.x;
  uint row0 = gl_WorkGroupID.y * kOpRows;
  uint col0 = gl_WorkGroupID.x * kLanes * kOpCols + lane;
  uint r = gl_WorkGroupID.z;

  table2 chunk[kOpRows][kOpCols];
  for (uint s = 0u; s < kOpRows; ++s)
    for (uint t = 0u; t < kOpCols; ++t) chunk[s][t] = table2(0.0);

  for (uint j0 = 0u; j0 < p.samples; j0 += kOpBlock) {
    table2 block[kOpRows][kOpCols];
    for (uint s = 0u; s < kOpRows; ++s)
      for (uint t = 0u; t < kOpCols; ++t) block[s][t] = table2(0.0);
    uint j1 = min(j0 + kOpBlock, p.samples);
    for (uint j = j0; j < j1; ++j) {
      uint base = (r * p.samples + j) * p.width;
      table2 c[kOpCols];
      // Tiles may overhang the grid: clamped reads stay inside the table, and their results are not stored.
      for (uint t = 0u; t < kOpCols; ++t) c[t] = colTable[base + min(p.colStart + col0 + t * kLanes, p.width - 1u)];
      for (uint s = 0u; s < kOpRows; ++s) {
        table2 b = rowTable[base + min(p.rowStart + row0 + s, p.width - 1u)];
        for (uint t = 0u; t < kOpCols; ++t)
          block[s][t] += table2(b.x * c[t].x - b.y * c[t].y, b.x * c[t].y + b.y * c[t].x);
      }
    }
    for (uint s = 0u; s < kOpRows; ++s)
      for (uint t = 0u; t < kOpCols; ++t) chunk[s][t] += block[s][t];
  }

  for (uint s = 0u; s < kOpRows; ++s) {
    uint row = row0 + s;
    for (uint t = 0u; t < kOpCols; ++t) {
      uint col = col0 + t * kLanes;
      if (row < p.rows && col < p.cols) {
        uint i = (r * p.rows + row) * p.cols + col;
        spec2 value = spec2(chunk[s][t]) / spec_t(p.n);
        spectrum[i] = p.accumulate != 0u ? spectrum[i] + value : value;
      }
    }
  }
}
