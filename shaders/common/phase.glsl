// Phasors from an exact phase. A phase is a uint32 p meaning p·2⁻³² turns: for fixed-point coordinates u and
// integer ω, p = ω·u (wrapping) is ω·x mod 1 exactly. We reduce to a quadrant in integers and evaluate our own
// polynomials on [−π/4, π/4], so accuracy (≈1e-7) does not depend on the driver's sin/cos (spec: 2⁻¹¹).
#ifndef STOCHSPEC_PHASE_GLSL
#define STOCHSPEC_PHASE_GLSL

// (cos a, sin a) for |a| ≤ π/4: Taylor to a⁹ / a¹⁰, truncation < 2e-9, below fp32 rounding.
vec2 cosSinQuarter(float a) {
  float a2 = a * a;
  float s = a * (1.0 + a2 * (-1.0 / 6.0 + a2 * (1.0 / 120.0 + a2 * (-1.0 / 5040.0 + a2 * (1.0 / 362880.0)))));
  float c = 1.0 + a2 * (-0.5 + a2 * (1.0 / 24.0 + a2 * (-1.0 / 720.0 + a2 * (1.0 / 40320.0 + a2 * (-1.0 / 3628800.0)))));
  return vec2(c, s);
}

// Returns (cos 2πp/2³², sin 2πp/2³²).
vec2 cosSinTurns(uint p) {
  uint q = (p + 0x20000000u) >> 30u;                                 // nearest quadrant
  int rem = int(p - (q << 30u));                                      // in [−2²⁹, 2²⁹): |a| ≤ π/4
  vec2 cs = cosSinQuarter(float(rem) * 1.46291807926715968e-9);  // 2π·2⁻³²
  switch (q & 3u) {
    case 0u: return cs;
    case 1u: return vec2(-cs.y, cs.x);
    case 2u: return -cs;
    default: return vec2(cs.y, -cs.x);
  }
}

// exp(−2πi·p/2³²) as (re, im).
vec2 phasor(uint p) {
  vec2 cs = cosSinTurns(p);
  return vec2(cs.x, -cs.y);
}

#ifdef SS_TABLE64  // needs fp64 and int64 (precision.glsl enables them)
#include "exact_math.glsl"

// The same in fp64 (GLSL has no fp64 sin/cos).
f64vec2 phasor64(uint p) {
  dvec2 cs = cosSinTurns64(p);
  return f64vec2(cs.x, -cs.y);
}
#endif

#endif
