#include "integrate/integrands.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <complex>
#include <map>
#include <numbers>

#include "common/error.h"
#include "common/quadrature.h"
#include "common/rng.h"

namespace stochspec {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr std::uint32_t kIntegrandBlock = 16;  // random-word blocks 16+: apart from the samplers' blocks 0–3

std::array<std::uint32_t, 4> words(const Integrand& f, std::uint32_t index) {
  return randomWords(f.seed, f.instance, index, kIntegrandBlock + std::uint32_t(f.family));
}

// A vertex coordinate strictly inside (0, 2³⁰).
std::int64_t innerCoordinate(std::uint32_t w) { return std::max<std::int64_t>(1, w >> 2); }

std::int64_t orient(std::int64_t ax, std::int64_t ay, std::int64_t bx, std::int64_t by, std::int64_t qx,
                    std::int64_t qy) {
  return (bx - ax) * (qy - ay) - (by - ay) * (qx - ax);
}

// q moved by (ε, ε²) is left of a→b: exact, and no moved point lies on an edge, so a partition of the square
// into triangles holds each point exactly once (the square's left and bottom sides move inwards).
bool leftOf(std::int64_t ax, std::int64_t ay, std::int64_t bx, std::int64_t by, std::int64_t qx, std::int64_t qy) {
  const std::int64_t c = orient(ax, ay, bx, by, qx, qy);
  if (c != 0) return c > 0;
  const std::int64_t dx = bx - ax, dy = by - ay;  // sign of dx·ε² − dy·ε
  return dy < 0 || (dy == 0 && dx > 0);
}

double twiceArea(const Triangle& t) { return double(orient(t.ax, t.ay, t.bx, t.by, t.cx, t.cy)); }

double piecewiseValue(const Integrand& f, std::int64_t qx, std::int64_t qy, int* covered) {
  double value = 0;
  for (const Triangle& t : f.triangles) {
    if (!leftOf(t.ax, t.ay, t.bx, t.by, qx, qy) || !leftOf(t.bx, t.by, t.cx, t.cy, qx, qy) ||
        !leftOf(t.cx, t.cy, t.ax, t.ay, qx, qy))
      continue;
    if (covered) ++*covered;
    if (f.family == IntegrandFamily::linear) {  // barycentric weights: sub-areas opposite each vertex
      const double la = double(orient(t.bx, t.by, t.cx, t.cy, qx, qy));
      const double lb = double(orient(t.cx, t.cy, t.ax, t.ay, qx, qy));
      const double lc = double(orient(t.ax, t.ay, t.bx, t.by, qx, qy));
      value += (la * t.wa + lb * t.wb + lc * t.wc) / (la + lb + lc);
    } else {
      value += t.wa;
    }
  }
  return value;
}

double smoothValue(const Integrand& f, double x, double y) {
  switch (f.family) {
    case IntegrandFamily::zonePlate: {
      const double r2 = (x - f.cx) * (x - f.cx) + (y - f.cy) * (y - f.cy);
      return 0.5 * (1 + std::cos(2 * kPi * f.zoneK * r2));
    }
    case IntegrandFamily::trig: {
      double v = f.c0;
      for (const TrigTerm& t : f.terms) {
        const double phase = 2 * kPi * (t.wx * x + t.wy * y);
        v += t.a * std::cos(phase) + t.b * std::sin(phase);
      }
      return v;
    }
    default: {
      const double r2 = (x - f.cx) * (x - f.cx) + (y - f.cy) * (y - f.cy);
      return f.amplitude * std::exp(-r2 / (2 * f.sigma * f.sigma));
    }
  }
}

bool piecewise(IntegrandFamily family) {
  return family == IntegrandFamily::occlusion || family == IntegrandFamily::constant ||
         family == IntegrandFamily::linear;
}

// Test case I: the quad through one random point per side, split into two triangles of weight 0, and the four
// corner triangles outside it of weight 1.
std::vector<Triangle> occlusionTriangles(const Integrand& f) {
  const auto w = words(f, 0);
  const std::int64_t s = kVertexScale, a = innerCoordinate(w[0]), b = innerCoordinate(w[1]), c = innerCoordinate(w[2]),
                     d = innerCoordinate(w[3]);
  auto tri = [](std::int64_t ax, std::int64_t ay, std::int64_t bx, std::int64_t by, std::int64_t cx, std::int64_t cy,
                double weight) { return Triangle{ax, ay, bx, by, cx, cy, weight, weight, weight}; };
  return {tri(0, 0, a, 0, 0, d, 1), tri(a, 0, s, 0, s, b, 1), tri(s, b, s, s, c, s, 1),
          tri(0, d, c, s, 0, s, 1), tri(a, 0, s, b, c, s, 0), tri(a, 0, c, s, 0, d, 0)};
}

// ∫_lo^hi exp(2πiκu²) du (a Fresnel integral), composite Gauss–Legendre: panels much shorter than one period.
std::complex<double> chirpIntegral(double k, double lo, double hi) {
  const int panels = 64 + int(8 * k * std::max(std::abs(lo), std::abs(hi)) * (hi - lo));
  return integrate1d([k](double u) { return std::polar(1.0, 2 * kPi * k * u * u); }, lo, hi, panels);
}

}  // namespace

IntegrandFamily parseIntegrandFamily(const std::string& name) {
  static const std::map<std::string, IntegrandFamily> names = {
      {"I", IntegrandFamily::occlusion},         {"II", IntegrandFamily::constant}, {"III", IntegrandFamily::linear},
      {"zoneplate", IntegrandFamily::zonePlate}, {"trig", IntegrandFamily::trig},   {"gauss", IntegrandFamily::gauss}};
  const auto it = names.find(name);
  if (it == names.end())
    throw Error(Exit::usage, "unknown integrand '" + name + "' (known: I, II, III, zoneplate, trig, gauss)");
  return it->second;
}

std::string integrandName(IntegrandFamily family) {
  static const char* const names[] = {"I", "II", "III", "zoneplate", "trig", "gauss"};
  return names[int(family)];
}

std::vector<Triangle> triangulateSquare(const std::vector<std::pair<std::int64_t, std::int64_t>>& inner) {
  const std::int64_t s = kVertexScale;
  std::vector<std::pair<std::int64_t, std::int64_t>> v = {{0, 0}, {s, 0}, {s, s}, {0, s}};
  v.insert(v.end(), inner.begin(), inner.end());
  std::vector<std::array<int, 3>> tris = {{0, 1, 2}, {0, 2, 3}};
  // Strictly inside the circumcircle of the counter-clockwise triangle t (fp64 on integers below 2³¹: the
  // result is checked below, and exact Delaunay-ness is not needed, only a tiling).
  auto inCircle = [&](const std::array<int, 3>& t, std::size_t p) {
    const double px = double(v[p].first), py = double(v[p].second);
    double m[3][3];
    for (int i = 0; i < 3; ++i) {
      const double dx = double(v[t[i]].first) - px, dy = double(v[t[i]].second) - py;
      m[i][0] = dx, m[i][1] = dy, m[i][2] = dx * dx + dy * dy;
    }
    return m[0][0] * (m[1][1] * m[2][2] - m[2][1] * m[1][2]) - m[0][1] * (m[1][0] * m[2][2] - m[2][0] * m[1][2]) +
               m[0][2] * (m[1][0] * m[2][1] - m[2][0] * m[1][1]) >
           0;
  };
  for (std::size_t p = 4; p < v.size(); ++p) {
    std::vector<std::array<int, 3>> keep;
    std::map<std::pair<int, int>, int> edges;  // directed edges of the cavity's triangles
    for (const auto& t : tris) {
      if (!inCircle(t, p)) {
        keep.push_back(t);
        continue;
      }
      for (int e = 0; e < 3; ++e) ++edges[{t[e], t[(e + 1) % 3]}];
    }
    for (const auto& [e, count] : edges)
      if (!edges.contains({e.second, e.first})) keep.push_back({e.first, e.second, int(p)});
    tris = std::move(keep);
  }
  std::vector<Triangle> out;
  std::int64_t total = 0;
  for (const auto& t : tris) {
    Triangle tri{v[t[0]].first, v[t[0]].second, v[t[1]].first, v[t[1]].second, v[t[2]].first, v[t[2]].second, 0, 0, 0};
    const std::int64_t a2 = orient(tri.ax, tri.ay, tri.bx, tri.by, tri.cx, tri.cy);
    if (a2 <= 0) throw Error(Exit::internal, "triangulation: a triangle is not counter-clockwise");
    total += a2;
    out.push_back(tri);
  }
  if (total != 2 * s * s) throw Error(Exit::internal, "triangulation does not tile the unit square");
  return out;
}

Integrand makeIntegrand(IntegrandFamily family, std::uint32_t seed, std::uint32_t instance,
                        const IntegrandParams& params) {
  Integrand f;
  f.family = family;
  f.seed = seed;
  f.instance = instance;
  switch (family) {
    case IntegrandFamily::occlusion:
      f.triangles = occlusionTriangles(f);
      break;
    case IntegrandFamily::constant:
    case IntegrandFamily::linear: {
      std::vector<std::pair<std::int64_t, std::int64_t>> inner;
      for (int i = 0; i < params.delaunayPoints; ++i) {
        const auto w = words(f, std::uint32_t(1 + i));
        inner.emplace_back(innerCoordinate(w[0]), innerCoordinate(w[1]));
      }
      f.triangles = triangulateSquare(inner);
      // Weights in (0, 1): per triangle (II) or per vertex, keyed by the vertex (III).
      for (std::size_t t = 0; t < f.triangles.size(); ++t) {
        Triangle& tri = f.triangles[t];
        if (family == IntegrandFamily::constant) {
          tri.wa = tri.wb = tri.wc = openUnit(words(f, std::uint32_t(1000 + t))[0]);
          continue;
        }
        auto vertexWeight = [&](std::int64_t x, std::int64_t y) {
          return openUnit(randomWords(f.seed ^ std::uint32_t(x), f.instance, std::uint32_t(y), kIntegrandBlock + 8)[0]);
        };
        tri.wa = vertexWeight(tri.ax, tri.ay), tri.wb = vertexWeight(tri.bx, tri.by);
        tri.wc = vertexWeight(tri.cx, tri.cy);
      }
      break;
    }
    case IntegrandFamily::zonePlate: {
      const auto w = words(f, 0);
      f.zoneK = params.zoneK;
      f.cx = 0.25 + 0.5 * openUnit(w[0]), f.cy = 0.25 + 0.5 * openUnit(w[1]);
      break;
    }
    case IntegrandFamily::trig: {
      const int band = params.trigBand;
      const double scale = 1 / std::sqrt(double(params.trigTerms));
      f.c0 = 2;
      auto known = [&](int wx, int wy) {
        for (const TrigTerm& t : f.terms)
          if ((t.wx == wx && t.wy == wy) || (t.wx == -wx && t.wy == -wy)) return true;
        return wx == 0 && wy == 0;
      };
      for (std::uint32_t j = 0; int(f.terms.size()) < params.trigTerms; ++j) {
        const auto w = words(f, j);
        int wx = int(w[0] % std::uint32_t(2 * band + 1)) - band, wy = int(w[1] % std::uint32_t(2 * band + 1)) - band;
        if (j < 3) wx = j == 1 ? 0 : band, wy = j == 0 ? 0 : band;  // aliases of a √N = B grid
        if (known(wx, wy)) continue;
        f.terms.push_back({wx, wy, scale * (2 * openUnit(w[2]) - 1), scale * (2 * openUnit(w[3]) - 1)});
      }
      break;
    }
    case IntegrandFamily::gauss: {
      const auto w = words(f, 0);
      f.cx = 0.3 + 0.4 * openUnit(w[0]), f.cy = 0.3 + 0.4 * openUnit(w[1]);
      f.sigma = 0.1 + 0.1 * openUnit(w[2]);
      break;
    }
  }
  // The analytic integrals.
  switch (family) {
    case IntegrandFamily::occlusion:
    case IntegrandFamily::constant:
    case IntegrandFamily::linear:
      for (const Triangle& t : f.triangles) f.reference += 0.5 * twiceArea(t) * 0x1p-60 * (t.wa + t.wb + t.wc) / 3;
      break;
    case IntegrandFamily::zonePlate:
      f.reference =
          0.5 + 0.5 * (chirpIntegral(f.zoneK, -f.cx, 1 - f.cx) * chirpIntegral(f.zoneK, -f.cy, 1 - f.cy)).real();
      break;
    case IntegrandFamily::trig:
      f.reference = f.c0;  // every term has a whole number of periods on the square
      break;
    case IntegrandFamily::gauss: {
      const double t = f.sigma * std::sqrt(2.0);
      auto axis = [&](double c) { return f.sigma * std::sqrt(kPi / 2) * (std::erf((1 - c) / t) + std::erf(c / t)); };
      f.reference = f.amplitude * axis(f.cx) * axis(f.cy);
      break;
    }
  }
  return f;
}

double evaluateIntegrand(const Integrand& f, std::uint32_t ux, std::uint32_t uy, int* covered) {
  if (piecewise(f.family)) return piecewiseValue(f, ux >> 2, uy >> 2, covered);
  return smoothValue(f, double(ux) * 0x1p-32, double(uy) * 0x1p-32);
}

double evaluateAt(const Integrand& f, double x, double y) {
  if (piecewise(f.family))
    return piecewiseValue(f, std::int64_t(std::floor(x * 0x1p30)), std::int64_t(std::floor(y * 0x1p30)), nullptr);
  return smoothValue(f, x, y);
}

std::vector<double> packIntegrand(const Integrand& f) {
  std::vector<double> p;
  switch (f.family) {
    case IntegrandFamily::occlusion:
    case IntegrandFamily::constant:
    case IntegrandFamily::linear:
      p.push_back(double(f.triangles.size()));
      for (const Triangle& t : f.triangles)
        p.insert(p.end(), {double(t.ax), double(t.ay), double(t.bx), double(t.by), double(t.cx), double(t.cy), t.wa,
                           t.wb, t.wc});
      break;
    case IntegrandFamily::zonePlate:
      p = {f.zoneK, f.cx, f.cy};
      break;
    case IntegrandFamily::trig:
      p = {double(f.terms.size()), f.c0};
      for (const TrigTerm& t : f.terms) p.insert(p.end(), {double(t.wx), double(t.wy), t.a, t.b});
      break;
    case IntegrandFamily::gauss:
      p = {f.cx, f.cy, f.sigma, f.amplitude};
      break;
  }
  return p;
}

}  // namespace stochspec
