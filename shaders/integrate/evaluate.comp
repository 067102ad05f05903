#version 460
#extension GL_GOOGLE_include_directive : require
#extension GL_EXT_shader_explicit_arithmetic_types_int64 : require
// evaluate: f at the N points of each realization, summed in fp64 inside the workgroup; only the sums leave.
// GLSL has no fp64 sin/cos/exp, so they are polynomials here after an exact or fp64 argument reduction.
#include "integrate_shared.h"
#include "exact_math.glsl"

layout(local_size_x_id = 0) in;
layout(constant_id = 0) const uint kGroup = kIntegrateGroup;
layout(push_constant) uniform Push { IntegratePush p; };
layout(std430, binding = 0) readonly buffer Points { uvec2 points[]; };
layout(std430, binding = 1) readonly buffer Params { double params[]; };
layout(std430, binding = 2) buffer Sums { IntegrateSum sums[]; };

shared double partialSum[kGroup];
shared uint partialCovered[kGroup];

const double kTwoPi = 6.283185307179586476925LF;

// (cos 2πt, sin 2πt) for |t| ≤ ½: reduced to the nearest quarter turn, then Taylor series on |θ| ≤ π/4
// (truncation < 1e-17).
dvec2 cosSin2Pi(double t) {
  double q = double(roundHalfEven(4.0LF * t));
  double theta = kTwoPi * (t - 0.25LF * q);
  double t2 = theta * theta;
  double c = 1.0LF, s = 1.0LF, term = 1.0LF;
  for (int k = 1; k <= 8; ++k) {
    term *= -t2 / double((2 * k - 1) * (2 * k));
    c += term;
  }
  term = 1.0LF;
  for (int k = 1; k <= 8; ++k) {
    term *= -t2 / double((2 * k) * (2 * k + 1));
    s += term;
  }
  s *= theta;
  int quadrant = int(q) & 3;
  if (quadrant == 1) return dvec2(-s, c);
  if (quadrant == 2) return dvec2(-c, -s);
  if (quadrant == 3) return dvec2(s, -c);
  return dvec2(c, s);
}

// exp(x) for x ≤ 0: x = k ln 2 + r with |r| ≤ ln 2 / 2 (Cody–Waite split of ln 2), Taylor series on r.
double expNegative(double x) {
  if (x < -700.0LF) return 0.0LF;
  double k = double(roundHalfEven(x * 1.4426950408889634074LF));
  double r = (x - k * 6.93147180369123816490e-01LF) - k * 1.90821492927058770002e-10LF;
  double sum = 1.0LF, term = 1.0LF;
  for (int i = 1; i <= 14; ++i) {
    term *= r / double(i);
    sum += term;
  }
  return ldexp(sum, int(k));
}

// Twice the signed area of (a, b, q): exact in int64 (coordinates < 2³⁰ + 1).
int64_t cross(i64vec2 a, i64vec2 b, i64vec2 q) { return (b.x - a.x) * (q.y - a.y) - (b.y - a.y) * (q.x - a.x); }

// A point on the edge a→b counts for this triangle iff the edge points down (or right when horizontal): that
// is the point moved by (ε, ε²), so each point of the square lies in exactly one triangle of a partition.
bool inside(int64_t c, i64vec2 a, i64vec2 b) { return c > 0 || (c == 0 && (b.y < a.y || (b.y == a.y && b.x > a.x))); }

double piecewise(uvec2 u, uint base, bool linear, inout uint covered) {
  i64vec2 q = i64vec2(u >> kTriangleShift);
  uint triangles = uint(params[base]);
  double value = 0.0LF;
  for (uint t = 0u; t < triangles; ++t) {
    uint o = base + 1u + 9u * t;
    i64vec2 a = i64vec2(int64_t(params[o]), int64_t(params[o + 1u]));
    i64vec2 b = i64vec2(int64_t(params[o + 2u]), int64_t(params[o + 3u]));
    i64vec2 c = i64vec2(int64_t(params[o + 4u]), int64_t(params[o + 5u]));
    int64_t ca = cross(b, c, q), cb = cross(c, a, q), cc = cross(a, b, q);
    if (!(inside(ca, b, c) && inside(cb, c, a) && inside(cc, a, b))) continue;
    covered += 1u;
    if (linear)
      value += (double(ca) * params[o + 6u] + double(cb) * params[o + 7u] + double(cc) * params[o + 8u]) /
               double(ca + cb + cc);
    else
      value += params[o + 6u];
  }
  return value;
}

double evaluate(uvec2 u, uint base, inout uint covered) {
  if (p.family == kIntegrandConstant || p.family == kIntegrandLinear)
    return piecewise(u, base, p.family == kIntegrandLinear, covered);
  dvec2 x = dvec2(u) * 2.3283064365386962890625e-10LF;  // 2⁻³², exact
  if (p.family == kIntegrandZonePlate) {
    dvec2 d = x - dvec2(params[base + 1u], params[base + 2u]);
    double t = params[base] * dot(d, d);
    return 0.5LF * (1.0LF + cosSin2Pi(t - double(roundHalfEven(t))).x);
  }
  if (p.family == kIntegrandTrig) {
    uint terms = uint(params[base]);
    double value = params[base + 1u];
    for (uint t = 0u; t < terms; ++t) {
      uint o = base + 2u + 4u * t;
      // ω·u modulo 2³² is the phase in turns, exactly.
      uint phase = uint(int(params[o])) * u.x + uint(int(params[o + 1u])) * u.y;
      dvec2 cs = cosSin2Pi(double(int(phase)) * 2.3283064365386962890625e-10LF);
      value += params[o + 2u] * cs.x + params[o + 3u] * cs.y;
    }
    return value;
  }
  dvec2 d = x - dvec2(params[base], params[base + 1u]);
  double s = params[base + 2u];
  return params[base + 3u] * expNegative(-dot(d, d) / (2.0LF * s * s));
}

void main() {
  uint r = gl_WorkGroupID.x;
  uint lane = gl_LocalInvocationID.x;
  uint g = p.realization0 + r;
  uint base = (g / p.perInstance) * p.stride;
  double sum = 0.0LF;
  uint covered = 0u;
  for (uint j = lane; j < p.n; j += kGroup) sum += evaluate(points[r * p.n + j], base, covered);
  partialSum[lane] = sum;
  partialCovered[lane] = covered;
  barrier();
  for (uint width = kGroup / 2u; width > 0u; width /= 2u) {
    if (lane < width) {
      partialSum[lane] += partialSum[lane + width];
      partialCovered[lane] += partialCovered[lane + width];
    }
    barrier();
  }
  if (lane == 0u) sums[g] = IntegrateSum(partialSum[0], partialCovered[0], 0u);
}
