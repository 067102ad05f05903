#version 460
#extension GL_GOOGLE_include_directive : require
#extension GL_EXT_shader_explicit_arithmetic_types_int64 : require
#extension GL_EXT_shader_explicit_arithmetic_types_float64 : require
// The O(N²) pass of the spatial measures over the pairs i < j of one realization (host/measures/measures.h):
//   pair correlation  exact integer counts of toroidal squared distances between the edge table's entries;
//   discrepancy       per row i, Σ_{j>i} K(x_i, x_j) for the five L2 kernels, a Neumaier-compensated fp64 sum in
//                     column order carried across dispatches;
//   minimum distance  per row i, min_{j>i} of the exact toroidal squared distance (uint64, units of 2⁻⁶⁴).
// Only integer ops and `precise` fp64 add, multiply, abs and max: the CPU twin (host/measures/cpu_measures.cpp)
// computes the same bits. The measures that are off are compiled out (specialization constant 1).
#include "shared.h"

layout(local_size_x_id = 0) in;
layout(constant_id = 0) const uint kGroup = kMeasureGroup;
layout(constant_id = 1) const uint kMeasures = 7u;
layout(push_constant) uniform Push { MeasurePush p; };
layout(std430, binding = 0) readonly buffer Points { uvec2 points[]; };
layout(std430, binding = 1) readonly buffer Edges { uint64_t edges[]; };  // bins + 1 squared edges, ceil'd
layout(std430, binding = 2) buffer Histogram { uint histogram[]; };       // added to (atomics: integers)
layout(std430, binding = 3) buffer RowSums { double rowSum[]; };          // [row · kinds + kind]
layout(std430, binding = 4) buffer RowComps { double rowComp[]; };        // Neumaier compensations
layout(std430, binding = 5) buffer RowMins { uint64_t rowMin[]; };

shared uvec2 tileU[kMeasureTile];
shared dvec2 tileX[kMeasureTile];
shared uint64_t edgeTable[kMeasureMaxBins + 1u];
shared uint bins[kMeasureMaxBins];

const double kUnit = 2.3283064365386962890625e-10lf;  // 2⁻³², exact
const bool kPcf = (kMeasures & kMeasurePcf) != 0u;
const bool kDisc = (kMeasures & kMeasureDiscrepancy) != 0u;
const bool kMin = (kMeasures & kMeasureMinDistance) != 0u;

// |a − b| on the torus's fixed-point axis: the wrapped difference, folded to [0, 2³¹].
uint axisDistance(uint a, uint b) {
  uint d = a - b;
  return d > 0x80000000u ? 0u - d : d;
}

// Neumaier's compensated sum: s + c carries the sum of the terms to about one rounding, whatever their number.
#define NEUMAIER(k, value)                                                   \
  {                                                                          \
    precise double v_ = (value);                                             \
    precise double t_ = s[k] + v_;                                           \
    precise double e_ = abs(s[k]) >= abs(v_) ? (s[k] - t_) + v_ : (v_ - t_) + s[k]; \
    c[k] += e_;                                                              \
    s[k] = t_;                                                               \
  }

void main() {
  const uint group = gl_WorkGroupID.y * gl_NumWorkGroups.x + gl_WorkGroupID.x;
  const uint local = gl_LocalInvocationID.x;
  const uint row = group * kGroup + local;  // row index within the block
  const uint i = p.i0 + row;
  const bool live = row < p.rows && i < p.n;
  const uint groupFirst = p.i0 + group * kGroup;

  if (kPcf) {
    for (uint b = local; b <= p.bins; b += kGroup) edgeTable[b] = edges[b];
    for (uint b = local; b < p.bins; b += kGroup) bins[b] = 0u;
  }
  uvec2 ui = live ? points[i] : uvec2(0u);
  precise dvec2 xi = dvec2(ui) * kUnit;
  precise double s[kDiscrepancyKinds], c[kDiscrepancyKinds];
  for (uint k = 0u; k < kDiscrepancyKinds; ++k) s[k] = c[k] = 0.0;
  uint64_t best = ~0ul;
  if (kDisc && live)
    for (uint k = 0u; k < kDiscrepancyKinds; ++k) {
      s[k] = rowSum[row * kDiscrepancyKinds + k];
      c[k] = rowComp[row * kDiscrepancyKinds + k];
    }
  if (kMin && live) best = rowMin[row];
  const float binScale = float(p.bins) * 2.0 * float(kUnit);

  const uint jEnd = min(p.j0 + p.cols, p.n);
  for (uint t0 = p.j0; t0 < jEnd; t0 += kMeasureTile) {
    const uint tEnd = min(t0 + kMeasureTile, jEnd);
    if (groupFirst + 1u >= tEnd) continue;  // uniform: no row of this group has a column j > i here
    barrier();
    for (uint t = local; t < tEnd - t0; t += kGroup) {
      tileU[t] = points[t0 + t];
      tileX[t] = dvec2(tileU[t]) * kUnit;
    }
    barrier();
    // No divergent `continue` in these loops: it would make the loop counters divergent to the compiler, and
    // every shared-memory read a per-invocation gather (lavapipe) instead of one read for all.
    for (uint t = 0u; t < tEnd - t0; ++t) {
      if (live && t0 + t > i) {
        const uvec2 uj = tileU[t];
        if (kPcf || kMin) {
          const uint64_t dx = uint64_t(axisDistance(ui.x, uj.x)), dy = uint64_t(axisDistance(ui.y, uj.y));
          const uint64_t d2 = dx * dx + dy * dy;
          if (kMin) best = min(best, d2);
          if (kPcf && d2 < edgeTable[p.bins]) {
            uint b = min(uint(sqrt(float(d2)) * binScale), p.bins - 1u);  // a guess, corrected exactly
            while (d2 < edgeTable[b]) --b;
            while (d2 >= edgeTable[b + 1u]) ++b;
            atomicAdd(bins[b], 1u);
          }
        }
        if (kDisc) {
          const dvec2 xj = tileX[t];
          precise dvec2 hi = abs(xi - 0.5), hj = abs(xj - 0.5), d = abs(xi - xj), m = max(xi, xj);
          precise dvec2 star = 1.0 - m;
          precise dvec2 centered = ((1.0 + 0.5 * hi) + 0.5 * hj) - 0.5 * d;
          precise dvec2 wrap = 1.5 - d * (1.0 - d);
          precise dvec2 symmetric = 1.0 - d;
          precise dvec2 general = 2.0 - m;
          NEUMAIER(0, star.x * star.y)
          NEUMAIER(1, centered.x * centered.y)
          NEUMAIER(2, wrap.x * wrap.y)
          NEUMAIER(3, symmetric.x * symmetric.y)
          NEUMAIER(4, general.x * general.y)
        }
      }
    }
  }

  if (kDisc && live)
    for (uint k = 0u; k < kDiscrepancyKinds; ++k) {
      rowSum[row * kDiscrepancyKinds + k] = s[k];
      rowComp[row * kDiscrepancyKinds + k] = c[k];
    }
  if (kMin && live) rowMin[row] = best;
  if (kPcf) {
    barrier();
    for (uint b = local; b < p.bins; b += kGroup)
      if (bins[b] != 0u) atomicAdd(histogram[b], bins[b]);
  }
}
