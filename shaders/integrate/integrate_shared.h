// The integration stage's constants and push block, read by shaders/integrate/evaluate.comp and the host.
// Integrand instances live in one fp64 buffer, `stride` doubles per instance (layouts below).
#ifndef STOCHSPEC_INTEGRATE_SHARED_H
#define STOCHSPEC_INTEGRATE_SHARED_H

#include "shared.h"

#ifdef __cplusplus
namespace stochspec::gpu {
#endif

// Integrand families of evaluate.comp.
//   piecewise constant / linear: [T, then T × (ax ay bx by cx cy wa wb wc)], vertices counter-clockwise in
//     fixed point of 2⁻³⁰ (exact integers in fp64); constant uses wa. Test cases I (6 triangles) and II/III.
//   zone plate: [κ, cx, cy]: f = ½(1 + cos(2πκ|x − c|²))
//   trig: [T, c0, then T × (ωx ωy a b)]: f = c0 + Σ a cos 2πω·x + b sin 2πω·x
//   gauss: [cx, cy, s, amplitude]: f = amplitude·exp(−|x − c|²/(2s²))
SS_CONST uint kIntegrandConstant = 0u;
SS_CONST uint kIntegrandLinear = 1u;
SS_CONST uint kIntegrandZonePlate = 2u;
SS_CONST uint kIntegrandTrig = 3u;
SS_CONST uint kIntegrandGauss = 4u;

SS_CONST uint kIntegrateGroup = 64u;  // one workgroup per realization; its threads share the N points
// Points are located in triangles on fixed point of 2⁻³⁰ (u >> 2): edge cross products then fit int64 exactly.
SS_CONST uint kTriangleShift = 2u;

// One realization's estimate: the fp64 sum of f over its N points, and how many triangles contained a point
// (summed over points; exactly N when point location is exact, 0 for families without triangles).
struct IntegrateSum {
  double sum;
  uint covered;
  uint pad;
};

struct IntegratePush {
  uint n;             // points per realization
  uint realization0;  // global index of the first realization of this batch (points hold the batch only)
  uint perInstance;   // realizations per integrand instance: instance = global realization / perInstance
  uint family;
  uint stride;  // doubles per instance in the parameter buffer
};

#ifdef __cplusplus
SS_ASSERT_PUSH(IntegratePush, 5, stride);
// std430: the double at 0, then the two words; the array stride is 16 (the double's alignment) in both.
static_assert(sizeof(IntegrateSum) == 16 && offsetof(IntegrateSum, covered) == 8 && offsetof(IntegrateSum, pad) == 12,
              "IntegrateSum: not the GLSL layout");
}  // namespace stochspec::gpu
#endif
#endif
