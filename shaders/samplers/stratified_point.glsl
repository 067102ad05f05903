// Grid-based strategies on a k×k grid: sample j sits in column j mod k, row j / k. With k = n (one row) the
// x coordinate is the strategy's 1D form, the y coordinate unused. CPU twin: host/samplers/cpu_samplers.cpp.
// Coordinates are fixed point (u = x·2³²): stratum arithmetic is exact in 64-bit integers, and adding a
// signed offset modulo 2³² is the toroidal wrap. Needs rng.glsl, phase.glsl and fixed_point.glsl.
#ifndef STOCHSPEC_STRATIFIED_POINT_GLSL
#define STOCHSPEC_STRATIFIED_POINT_GLSL

// Offset d (in units of the unit square) rounded to fixed point and added modulo one turn.
uint wrapAdd(uint u, double d) { return uint(int64_t(u) + int64_t(roundEven(d * 4294967296.0LF))); }

double unpackScale(uint lo, uint hi) { return packDouble2x32(uvec2(lo, hi)); }

// Two independent N(0, 1) numbers by Box–Muller, the angle taken as an exact phase (fp32).
vec2 gaussianPair(uvec2 w) {
  float radius = sqrt(-2.0 * log((float(w.x) + 0.5) * 2.3283064365386963e-10));
  return radius * cosSinTurns(w.y);
}

uvec2 stratifiedPoint(SamplerPush p, uint j, uint realization) {
  uvec2 cell = uvec2(j % p.k, j / p.k);
  if (p.family == kStratGrid) return uvec2(centre(cell.x, p.k), centre(cell.y, p.k));
  if (p.family == kStratUJitter) {
    uvec2 t = randomWords(p.seed, realization, kRealizationDraw, 0u).xy;
    return uvec2(inStratum(cell.x, t.x, p.k), inStratum(cell.y, t.y, p.k));
  }
  if (p.family == kStratJitter) {
    uvec2 t = randomWords(p.seed, realization, j, 0u).xy;
    return uvec2(inStratum(cell.x, t.x, p.k), inStratum(cell.y, t.y, p.k));
  }
  if (p.family == kStratGJitter) {
    vec2 g = gaussianPair(randomWords(p.seed, realization, j, 0u).xy);
    double scale = unpackScale(p.jitterLo, p.jitterHi);
    return uvec2(wrapAdd(centre(cell.x, p.k), double(g.x) * scale), wrapAdd(centre(cell.y, p.k), double(g.y) * scale));
  }
  if (p.family == kStratBJitter) {
    // Uniform in [−σ/k, σ/k): (2w − 2³²)·2⁻³²·σ/k, exact in fp64 up to the one rounding of the product.
    uvec2 w = randomWords(p.seed, realization, j, 0u).xy;
    double scale = unpackScale(p.jitterLo, p.jitterHi) * 2.3283064365386963e-10LF;
    double dx = double(int64_t(w.x) * 2l - 4294967296l) * scale;
    double dy = double(int64_t(w.y) * 2l - 4294967296l) * scale;
    return uvec2(wrapAdd(centre(cell.x, p.k), dx), wrapAdd(centre(cell.y, p.k), dy));
  }
  if (p.family == kStratUGJitter) {
    uvec2 t = randomWords(p.seed, realization, kRealizationDraw, 0u).xy;
    double shift = unpackScale(p.shiftLo, p.shiftHi) * 2.3283064365386963e-10LF;  // β/k per unit of t·2⁻³²
    vec2 g = gaussianPair(randomWords(p.seed, realization, j, 0u).xy);
    double scale = unpackScale(p.jitterLo, p.jitterHi);
    return uvec2(wrapAdd(centre(cell.x, p.k), double(t.x) * shift + double(g.x) * scale),
                 wrapAdd(centre(cell.y, p.k), double(t.y) * shift + double(g.y) * scale));
  }
  // kStratRotGrid: rotate the centred grid about (½, ½), then shift, all on the torus.
  uvec4 t = randomWords(p.seed, realization, kRealizationDraw, 0u);
  vec2 cs = cosSinTurns(t.z);
  double a = (double(cell.x) + 0.5LF) / double(p.k) - 0.5LF, b = (double(cell.y) + 0.5LF) / double(p.k) - 0.5LF;
  return uvec2(wrapAdd(t.x + 0x80000000u, double(cs.x) * a - double(cs.y) * b),
               wrapAdd(t.y + 0x80000000u, double(cs.y) * a + double(cs.x) * b));
}

#endif
