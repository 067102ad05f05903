// Grid-based strategies on a k×k grid: sample j sits in column j mod k, row j / k. With k = n (one row) the
// x coordinate is the strategy's 1D form, the y coordinate unused. CPU twin: host/samplers/cpu_samplers.cpp.
// Coordinates are fixed point (u = x·2³²): stratum arithmetic is exact in 64-bit integers, and adding a
// signed offset modulo 2³² is the toroidal wrap. Offsets are fp64 made of exactly rounded operations only
// (exact_math.glsl), so the points are the same bits on every device. Needs rng.glsl, fixed_point.glsl and
// exact_math.glsl.
#ifndef STOCHSPEC_STRATIFIED_POINT_GLSL
#define STOCHSPEC_STRATIFIED_POINT_GLSL

// Offset d (in units of the unit square) rounded to fixed point and added modulo one turn.
uint wrapAdd(uint u, double d) { return uint(int64_t(u) + roundHalfEven(d * 4294967296.0LF)); }

// x + d wrapped or, with `clampToSquare`, clamped into [0, 1 − 2⁻³²] (the jitter's border option).
uint offsetAdd(uint u, double d, uint clampToSquare) {
  int64_t v = int64_t(u) + roundHalfEven(d * 4294967296.0LF);
  if (clampToSquare == 0u) return uint(v);
  return uint(v < 0l ? 0l : (v > 4294967295l ? 4294967295l : v));
}

double unpackScale(uint lo, uint hi) { return packDouble2x32(uvec2(lo, hi)); }

// Uniform in [−s, s) per axis: (2w − 2³²)·2⁻³²·s, exact in fp64 up to the one rounding of the product.
dvec2 boxOffset(uvec2 w, double s) {
  double scale = s * 2.3283064365386963e-10LF;
  precise double dx = double(int64_t(w.x) * 2l - 4294967296l) * scale;
  precise double dy = double(int64_t(w.y) * 2l - 4294967296l) * scale;
  return dvec2(dx, dy);
}

// Uniform in the open disc of radius s: the first pair of words of randomWords(seed, realization, j, b),
// b = 0, 1, …, whose box offset lies inside it (an exact integer test); 0 after kDiscBlocks blocks (< 1e-42).
dvec2 discOffset(uint seed, uint realization, uint j, double s) {
  for (uint b = 0u; b < kDiscBlocks; ++b) {
    uvec4 w = randomWords(seed, realization, j, b);
    for (uint pair = 0u; pair < 2u; ++pair) {
      uvec2 u = pair == 0u ? w.xy : w.zw;
      int64_t x = int64_t(u.x) - 2147483648l, y = int64_t(u.y) - 2147483648l;
      if (uint64_t(x * x) + uint64_t(y * y) < 4611686018427387904ul) return boxOffset(u, s);
    }
  }
  return dvec2(0.0LF);
}

uvec2 stratifiedPoint(SamplerPush p, uint j, uint realization) {
  uvec2 cell = uvec2(j % p.k, j / p.k);
  uint clampToSquare = p.flags & kSamplerClamp;
  if (p.family == kFamilyGrid) return uvec2(centre(cell.x, p.k), centre(cell.y, p.k));
  if (p.family == kFamilyUJitter) {
    uvec2 t = randomWords(p.seed, realization, kRealizationDraw, 0u).xy;
    return uvec2(inStratum(cell.x, t.x, p.k), inStratum(cell.y, t.y, p.k));
  }
  if (p.family == kFamilyJitter) {
    uvec2 t = randomWords(p.seed, realization, j, 0u).xy;
    return uvec2(inStratum(cell.x, t.x, p.k), inStratum(cell.y, t.y, p.k));
  }
  if (p.family == kFamilyGJitter) {
    dvec2 g = gaussianPair64(randomWords(p.seed, realization, j, 0u).xy);
    precise dvec2 d = g * unpackScale(p.jitterLo, p.jitterHi);
    return uvec2(offsetAdd(centre(cell.x, p.k), d.x, clampToSquare), offsetAdd(centre(cell.y, p.k), d.y, clampToSquare));
  }
  if (p.family == kFamilyBJitter && (p.flags & kSamplerRadial) != 0u) {
    dvec2 d = discOffset(p.seed, realization, j, unpackScale(p.jitterLo, p.jitterHi));
    return uvec2(wrapAdd(centre(cell.x, p.k), d.x), wrapAdd(centre(cell.y, p.k), d.y));
  }
  if (p.family == kFamilyBJitter) {
    dvec2 d = boxOffset(randomWords(p.seed, realization, j, 0u).xy, unpackScale(p.jitterLo, p.jitterHi));
    return uvec2(offsetAdd(centre(cell.x, p.k), d.x, clampToSquare), offsetAdd(centre(cell.y, p.k), d.y, clampToSquare));
  }
  if (p.family == kFamilyUGJitter) {
    uvec2 t = randomWords(p.seed, realization, kRealizationDraw, 0u).xy;
    double shift = unpackScale(p.shiftLo, p.shiftHi) * 2.3283064365386963e-10LF;  // β/k per unit of t·2⁻³²
    dvec2 g = gaussianPair64(randomWords(p.seed, realization, j, 0u).xy);
    double scale = unpackScale(p.jitterLo, p.jitterHi);
    precise dvec2 d = dvec2(t) * shift + g * scale;
    return uvec2(wrapAdd(centre(cell.x, p.k), d.x), wrapAdd(centre(cell.y, p.k), d.y));
  }
  if (p.family == kFamilyRotGrid) {  // rotate the cell centres about (½, ½), then shift, all on the torus
    uvec4 t = randomWords(p.seed, realization, kRealizationDraw, 0u);
    dvec2 cs = cosSinTurns64(t.z);
    // The fixed-point cell centre relative to (½, ½), exact in fp64 (no division).
    double a = double(int(centre(cell.x, p.k) - 0x80000000u)) * 2.3283064365386963e-10LF;
    double b = double(int(centre(cell.y, p.k) - 0x80000000u)) * 2.3283064365386963e-10LF;
    precise dvec2 d = dvec2(cs.x * a - cs.y * b, cs.y * a + cs.x * b);
    return uvec2(wrapAdd(t.x + 0x80000000u, d.x), wrapAdd(t.y + 0x80000000u, d.y));
  }
  return uvec2(kUnknownFamilyWord);
}

#endif
