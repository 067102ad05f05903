// Phasors from an exact phase. A phase is a uint32 p meaning p·2⁻³² turns: for fixed-point coordinates u and
// integer ω, p = ω·u (wrapping) is ω·x mod 1 exactly. We reduce to a quadrant in integers and evaluate our own
// polynomials on [−π/4, π/4], so accuracy (≈1e-7) does not depend on the driver's sin/cos (spec: 2⁻¹¹).
#ifndef STOCHSPEC_PHASE_GLSL
#define STOCHSPEC_PHASE_GLSL

// Returns (cos 2πp/2³², sin 2πp/2³²).
vec2 cosSinTurns(uint p) {
  uint q = (p + 0x20000000u) >> 30u;            // nearest quadrant
  int rem = int(p - (q << 30u));                 // in [−2²⁹, 2²⁹): |a| ≤ π/4
  float a = float(rem) * 1.46291807926715968e-9; // 2π·2⁻³²
  float a2 = a * a;
  // Taylor to a⁹ / a¹⁰: truncation < 2e-9 on [−π/4, π/4], below fp32 rounding.
  float s = a * (1.0 + a2 * (-1.0 / 6.0 + a2 * (1.0 / 120.0 + a2 * (-1.0 / 5040.0 + a2 * (1.0 / 362880.0)))));
  float c = 1.0 + a2 * (-0.5 + a2 * (1.0 / 24.0 + a2 * (-1.0 / 720.0 + a2 * (1.0 / 40320.0 + a2 * (-1.0 / 3628800.0)))));
  switch (q & 3u) {
    case 0u: return vec2(c, s);
    case 1u: return vec2(-s, c);
    case 2u: return vec2(-c, -s);
    default: return vec2(s, -c);
  }
}

// exp(−2πi·p/2³²) as (re, im).
vec2 phasor(uint p) {
  vec2 cs = cosSinTurns(p);
  return vec2(cs.x, -cs.y);
}

#ifdef SS_TABLE64  // needs fp64 (precision.glsl enables it)
// The same in fp64: GLSL has no fp64 sin/cos, so Taylor series to a¹⁷ / a¹⁸ on [−π/4, π/4]
// (truncation < 1e-19, below fp64 rounding).
f64vec2 phasor64(uint p) {
  uint q = (p + 0x20000000u) >> 30u;
  int rem = int(p - (q << 30u));
  double a = double(rem) * 1.4629180792671596811e-9LF;  // 2π·2⁻³²
  double a2 = a * a;
  double s = 1.0LF / 355687428096000.0LF;  // 1/17!
  s = 1.0LF / 1307674368000.0LF - a2 * s;  // 1/15!
  s = 1.0LF / 6227020800.0LF - a2 * s;
  s = 1.0LF / 39916800.0LF - a2 * s;
  s = 1.0LF / 362880.0LF - a2 * s;
  s = 1.0LF / 5040.0LF - a2 * s;
  s = 1.0LF / 120.0LF - a2 * s;
  s = 1.0LF / 6.0LF - a2 * s;
  s = a * (1.0LF - a2 * s);
  double c = 1.0LF / 6402373705728000.0LF;  // 1/18!
  c = 1.0LF / 20922789888000.0LF - a2 * c;  // 1/16!
  c = 1.0LF / 87178291200.0LF - a2 * c;
  c = 1.0LF / 479001600.0LF - a2 * c;
  c = 1.0LF / 3628800.0LF - a2 * c;
  c = 1.0LF / 40320.0LF - a2 * c;
  c = 1.0LF / 720.0LF - a2 * c;
  c = 1.0LF / 24.0LF - a2 * c;
  c = 0.5LF - a2 * c;
  c = 1.0LF - a2 * c;
  f64vec2 cs;
  switch (q & 3u) {
    case 0u: cs = f64vec2(c, s); break;
    case 1u: cs = f64vec2(-s, c); break;
    case 2u: cs = f64vec2(-c, -s); break;
    default: cs = f64vec2(s, -c); break;
  }
  return f64vec2(cs.x, -cs.y);
}
#endif

#endif
