// fp64 elementary functions built only from operations that every device and every llvmpipe code path computes
// exactly the same way: integer arithmetic, bit moves, and correctly rounded fp64 add and multiply, all marked
// `precise` so that no compiler fuses or reorders them. The driver's own roundEven, log, sqrt, sin and cos are
// not (llvmpipe's fp64 roundEven returns x unrounded above 2²⁴ when the CPU lacks AVX-512; its transcendentals
// use fused multiply-adds where the CPU has them), so a result built on them depends on the machine.
// CPU twin, operation for operation: host/common/exact_math.cpp (docs/determinism.md). Needs the int64 and
// float64 arithmetic extensions.
#ifndef STOCHSPEC_EXACT_MATH_GLSL
#define STOCHSPEC_EXACT_MATH_GLSL

// x rounded to the nearest integer, ties to even, for |x| < 2⁶²: from the bits, in integer arithmetic.
int64_t roundHalfEven(double x) {
  uvec2 bits = unpackDouble2x32(x);
  int biased = int((bits.y >> 20u) & 0x7ffu);
  if (biased < 1022) return 0l;  // |x| < ½
  uint64_t mantissa = (uint64_t((bits.y & 0xfffffu) | 0x100000u) << 32u) | uint64_t(bits.x);
  int shift = 1075 - biased;  // |x| = mantissa · 2^−shift
  uint64_t magnitude;
  if (shift <= 0) {
    magnitude = mantissa << uint(-shift);
  } else {
    magnitude = mantissa >> uint(shift);
    uint64_t rest = mantissa - (magnitude << uint(shift)), tie = 1ul << uint(shift - 1);
    if (rest > tie || (rest == tie && (magnitude & 1ul) != 0ul)) magnitude += 1ul;
  }
  return (bits.y >> 31u) != 0u ? -int64_t(magnitude) : int64_t(magnitude);
}

// ln((w + ½)·2⁻³²), the open unit interval's logarithm: v = 2w + 1 = 2^e·m exactly, m reduced to [2/3, 4/3),
// ln m = f·P(f) with f = m − 1 exact and P a degree-22 fit of ln(1 + f)/f (relative error 3e-19); ln 2 split
// in two (Cody–Waite) so that e·ln 2 adds no rounding. Within 1.4 ulp of ln.
double lnOpenUnit(uint w) {
  const double kCoeffs[23] = double[](
      0.08026834214620161LF, -0.08373260231096642LF, 0.03622830559986007LF, -0.03815220754919784LF,
      0.05453355182757764LF, -0.057533550809073984LF, 0.05862841738801165LF, -0.06229710708506344LF,
      0.06667957333928054LF, -0.07144199204062428LF, 0.07692252088767666LF, -0.08333275517949473LF,
      0.09090910622813178LF, -0.10000001592797418LF, 0.11111111085403497LF, -0.12499999973271024LF,
      0.14285714285953424LF, -0.16666666666915303LF, 0.19999999999998974LF, -0.24999999999998934LF,
      0.33333333333333337LF, -0.5LF, 1.0LF);
  precise double v = double(w) * 2.0LF + 1.0LF;  // exact: below 2³³
  uvec2 bits = unpackDouble2x32(v);
  int e = int(bits.y >> 20u) - 1023;
  precise double m = packDouble2x32(uvec2(bits.x, (bits.y & 0xfffffu) | 0x3ff00000u));  // v·2^−e in [1, 2)
  if (m >= 1.3333333333333333LF) {
    m *= 0.5LF;
    e += 1;
  }
  precise double f = m - 1.0LF;
  precise double poly = kCoeffs[0];
  for (int i = 1; i < 23; ++i) poly = poly * f + kCoeffs[i];
  precise double k = double(e - 33);
  precise double result = k * 6.93147180369123816490e-01LF + (k * 1.90821492927058770002e-10LF + f * poly);
  return result;
}

// √x for normal x > 0: a reciprocal square root guessed from the exponent bits, four Newton steps (each squares
// the relative error: 0.04 → 2e-21), then one Heron correction of √x = x·(1/√x). Within 1 ulp of √x.
double sqrtPositive(double x) {
  uvec2 bits = unpackDouble2x32(x);
  precise double y = packDouble2x32(uvec2(0u, 0x5fe6eb50u - (bits.y >> 1u)));
  for (int i = 0; i < 4; ++i) y = y * (1.5LF - 0.5LF * x * y * y);
  precise double s = x * y;
  precise double root = s + 0.5LF * y * (x - s * s);
  return root;
}

// (cos 2πp/2³², sin 2πp/2³²) in fp64: the quadrant in integers, then Taylor series to a¹⁷ / a¹⁸ on
// |a| ≤ π/4 (truncation < 1e-19).
dvec2 cosSinTurns64(uint p) {
  uint q = (p + 0x20000000u) >> 30u;
  int rem = int(p - (q << 30u));
  precise double a = double(rem) * 1.4629180792671596811e-9LF;  // 2π·2⁻³²
  precise double a2 = a * a;
  precise double s = 1.0LF / 355687428096000.0LF;  // 1/17!
  s = 1.0LF / 1307674368000.0LF - a2 * s;          // 1/15!
  s = 1.0LF / 6227020800.0LF - a2 * s;
  s = 1.0LF / 39916800.0LF - a2 * s;
  s = 1.0LF / 362880.0LF - a2 * s;
  s = 1.0LF / 5040.0LF - a2 * s;
  s = 1.0LF / 120.0LF - a2 * s;
  s = 1.0LF / 6.0LF - a2 * s;
  s = a * (1.0LF - a2 * s);
  precise double c = 1.0LF / 6402373705728000.0LF;  // 1/18!
  c = 1.0LF / 20922789888000.0LF - a2 * c;          // 1/16!
  c = 1.0LF / 87178291200.0LF - a2 * c;
  c = 1.0LF / 479001600.0LF - a2 * c;
  c = 1.0LF / 3628800.0LF - a2 * c;
  c = 1.0LF / 40320.0LF - a2 * c;
  c = 1.0LF / 720.0LF - a2 * c;
  c = 1.0LF / 24.0LF - a2 * c;
  c = 0.5LF - a2 * c;
  c = 1.0LF - a2 * c;
  switch (q & 3u) {
    case 0u: return dvec2(c, s);
    case 1u: return dvec2(-s, c);
    case 2u: return dvec2(-c, -s);
    default: return dvec2(s, -c);
  }
}

// Two independent N(0, 1) numbers from two uniform words by Box–Muller, in the functions above.
dvec2 gaussianPair64(uvec2 w) {
  precise double radius = sqrtPositive(-2.0LF * lnOpenUnit(w.x));
  precise dvec2 g = radius * cosSinTurns64(w.y);
  return g;
}

#endif
