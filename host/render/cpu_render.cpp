#include "render/cpu_render.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "../../shaders/render/render_shared.h"  // beside its shader: domain ids
#include "render/geometry.h"
#include "render/pixel_stats.h"

namespace stochspec {
namespace {

constexpr double kPi = std::numbers::pi;

struct Context {
  const RenderSetup& setup;
  const Scene& scene;
  double epsilon;
  bool defocus, softShadows, motion;
};

std::array<double, 2> unit2(const std::array<std::uint32_t, 2>& u) { return {u[0] * 0x1p-32, u[1] * 0x1p-32}; }

std::array<double, 2> concentric(const std::array<double, 2>& u) {
  const double ox = 2 * u[0] - 1, oy = 2 * u[1] - 1;
  if (ox == 0 && oy == 0) return {0, 0};
  double r, theta;
  if (std::abs(ox) > std::abs(oy)) {
    r = ox, theta = 0.25 * kPi * (oy / ox);
  } else {
    r = oy, theta = 0.5 * kPi - 0.25 * kPi * (ox / oy);
  }
  return {r * std::cos(theta), r * std::sin(theta)};
}

std::array<double, 2> sample(const Context& c, std::uint32_t id, std::uint32_t realization, std::uint32_t e) {
  return unit2(domainPoint(*c.setup.domain(id), realization, e));
}

Vec3 shapeOrigin(const Context& c, const Shape& s, double dt) {
  return c.motion ? s.center + s.velocity * dt : s.center;
}

double planeHit(const Vec3& p, const Vec3& n, const Vec3& o, const Vec3& d) {
  const double denom = glm::dot(n, d);
  return denom == 0 ? -1 : glm::dot(n, p - o) / denom;
}

bool inParallelogram(const Vec3& q, const Vec3& a, const Vec3& b) {
  const Vec3 m = glm::cross(a, b);
  const double mm = glm::dot(m, m), u = glm::dot(glm::cross(q, b), m) / mm, v = glm::dot(glm::cross(a, q), m) / mm;
  return u >= 0 && u <= 1 && v >= 0 && v <= 1;
}

// Nearest hit in (ε, tMax) at shutter time dt, or tMax; n: the geometric normal there.
double hitShape(const Context& c, const Shape& s, double dt, const Vec3& o, const Vec3& d, double tMax, Vec3& n) {
  const Vec3 p = shapeOrigin(c, s, dt);
  if (s.kind == ShapeKind::sphere) {
    const Vec3 oc = o - p;
    const double b = glm::dot(oc, d), disc = b * b - (glm::dot(oc, oc) - s.radius * s.radius);
    if (disc < 0) return tMax;
    const double root = std::sqrt(disc);
    double t = -b - root;
    if (t <= c.epsilon) t = -b + root;
    if (t <= c.epsilon || t >= tMax) return tMax;
    n = (o + d * t - p) * (1 / s.radius);
    return t;
  }
  n = s.kind == ShapeKind::quad ? glm::cross(s.edge1, s.edge2) : s.normal;
  const double t = planeHit(p, n, o, d);
  if (t <= c.epsilon || t >= tMax) return tMax;
  const Vec3 q = o + d * t - p;
  if (s.kind == ShapeKind::disc) return glm::dot(q, q) <= s.radius * s.radius ? t : tMax;
  return inParallelogram(q, s.edge1, s.edge2) ? t : tMax;
}

double hitLight(const Context& c, const Light& l, const Vec3& o, const Vec3& d, double tMax) {
  const double t = planeHit(l.position, lightNormal(l), o, d);
  if (t <= c.epsilon || t >= tMax) return tMax;
  const Vec3 q = o + d * t - l.position;
  if (l.kind == LightKind::disc) return glm::dot(q, q) <= l.radius * l.radius ? t : tMax;
  return inParallelogram(q, l.edge1, l.edge2) ? t : tMax;
}

bool occluded(const Context& c, const Vec3& o, const Vec3& d, double tMax, double dt) {
  Vec3 n;
  for (const Shape& s : c.scene.shapes)
    if (hitShape(c, s, dt, o, d, tMax, n) < tMax) return true;
  return false;
}

double lightTerm(const Context& c, const Vec3& x, const Vec3& n, const Vec3& y, const Vec3& ny, double dt) {
  Vec3 w = y - x;
  const double dist2 = glm::dot(w, w), dist = std::sqrt(dist2);
  w = w * (1 / dist);
  const double cosX = glm::dot(n, w), cosY = -glm::dot(ny, w);
  if (cosX <= 0 || cosY <= 0) return 0;
  if (occluded(c, x + n * c.epsilon, w, dist - 2 * c.epsilon, dt)) return 0;
  return cosX * cosY / dist2;
}

Vec3 direct(const Context& c, const Vec3& x, const Vec3& n, double dt, std::uint32_t lightRealization) {
  Vec3 sum{0, 0, 0};
  for (const Light& l : c.scene.lights) {
    if (l.kind == LightKind::point) {
      Vec3 w = l.position - x;
      const double dist2 = glm::dot(w, w), dist = std::sqrt(dist2);
      w = w * (1 / dist);
      const double cosX = glm::dot(n, w);
      if (cosX > 0 && !occluded(c, x + n * c.epsilon, w, dist - 2 * c.epsilon, dt)) sum += l.intensity * (cosX / dist2);
      continue;
    }
    const auto [a, b] = lightAxes(l);
    const Vec3 ny = lightNormal(l);
    double estimate = 0;
    if (c.softShadows) {
      for (int k = 0; k < c.scene.lightSamples; ++k) {
        const auto u = sample(c, gpu::kDomainLight, lightRealization, std::uint32_t(k));
        Vec3 y;
        if (l.kind == LightKind::disc) {
          const auto q = concentric(u);
          y = l.position + (a * (l.radius * q[0]) + b * (l.radius * q[1]));
        } else {
          y = l.position + (a * u[0] + b * u[1]);
        }
        estimate += lightTerm(c, x, n, y, ny, dt);
      }
      estimate /= c.scene.lightSamples;
    } else {  // soft shadows off: a point emitter at the light's centre
      const Vec3 y = l.kind == LightKind::disc ? l.position : l.position + (a + b) * 0.5;
      estimate = lightTerm(c, x, n, y, ny, dt);
    }
    sum += l.intensity * (lightArea(l) * estimate);
  }
  return sum;
}

Vec3 radiance(const Context& c, const Vec3& o, const Vec3& d, double dt, std::uint32_t lightRealization) {
  double tMax = std::numeric_limits<double>::max();
  const Shape* nearest = nullptr;
  const Light* light = nullptr;
  Vec3 n, hitN{0, 0, 0};
  for (const Shape& s : c.scene.shapes) {
    const double t = hitShape(c, s, dt, o, d, tMax, n);
    if (t < tMax) tMax = t, nearest = &s, hitN = n;
  }
  for (const Light& l : c.scene.lights) {
    if (!l.area()) continue;
    const double t = hitLight(c, l, o, d, tMax);
    if (t < tMax) tMax = t, light = &l;
  }
  if (light) return glm::dot(lightNormal(*light), d) < 0 ? light->intensity : Vec3{0, 0, 0};
  if (!nearest) return c.scene.background;
  const Vec3 x = o + d * tMax;
  n = glm::normalize(hitN);
  if (glm::dot(n, d) > 0) n = -n;
  const Vec3 e = direct(c, x, n, dt, lightRealization);
  return nearest->emission + nearest->albedo / kPi * e;
}

}  // namespace

std::array<double, 6> renderPixelStatsOnCpu(const RenderSetup& setup, int x, int y, RealizationRange estimates) {
  const Scene& scene = setup.scene;
  const Context c{setup,
                  scene,
                  rayEpsilon(scene),
                  setup.effects.on(Effect::defocus),
                  setup.effects.on(Effect::softShadows),
                  setup.effects.on(Effect::motionBlur)};
  const CameraFrame f = cameraFrame(scene.camera);
  const int w = scene.camera.width, h = scene.camera.height;
  const auto pixel = std::uint32_t(y * w + x);
  const double shutter = scene.camera.shutterClose - scene.camera.shutterOpen;
  std::array<double, 6> stats{};
  for (int i = 0; i < estimates.count; ++i) {
    const auto e = std::uint32_t(estimates.first + i);
    const auto film = setup.effects.on(Effect::antialiasing) ? sample(c, gpu::kDomainPixel, pixel, e)
                                                             : std::array<double, 2>{0.5, 0.5};
    const double sx = 2 * (x + film[0]) / w - 1, sy = 1 - 2 * (y + film[1]) / h;
    Vec3 dir = f.forward + (f.right * sx + f.up * sy);
    Vec3 origin = f.position;
    if (c.defocus) {
      const auto l = concentric(sample(c, gpu::kDomainLens, pixel, e));
      const double a = scene.camera.apertureRadius;
      origin = f.position + (glm::normalize(f.right) * (a * l[0]) + glm::normalize(f.up) * (a * l[1]));
      dir = f.position + dir * scene.camera.focusDistance - origin;
    }
    const double dt = c.motion ? shutter * sample(c, gpu::kDomainTime, pixel, e)[0] : 0;
    const Vec3 v = radiance(c, origin, glm::normalize(dir), dt, pixel * std::uint32_t(setup.spp) + e);
    for (int k = 0; k < 3; ++k) addEstimate(&stats[2 * std::size_t(k)], v[k], double(i + 1));
  }
  return stats;
}

std::array<double, 3> renderPixelOnCpu(const RenderSetup& setup, int x, int y) {
  const auto s = renderPixelStatsOnCpu(setup, x, y, {0, setup.spp});
  return {s[0], s[2], s[4]};
}

Image renderOnCpu(const RenderSetup& setup) {
  Image image{setup.scene.camera.width, setup.scene.camera.height, {}};
  image.rgb.resize(3 * std::size_t(image.width) * image.height);
  for (int y = 0; y < image.height; ++y)
    for (int x = 0; x < image.width; ++x) {
      const auto v = renderPixelOnCpu(setup, x, y);
      for (int k = 0; k < 3; ++k) image.rgb[3 * (std::size_t(y) * image.width + x) + k] = float(v[k]);
    }
  return image;
}

TwinComparison compareWithTwin(const RenderSetup& setup, const Image& gpu, int spread) {
  return compareWithTwin(setup, gpu, spread, {0, setup.spp});
}

TwinComparison compareWithTwin(const RenderSetup& setup, const Image& gpu, int spread, RealizationRange estimates) {
  const Scene& scene = setup.scene;
  double brightest = std::max(1.0f, *std::max_element(gpu.rgb.begin(), gpu.rgb.end()));
  for (const Shape& s : scene.shapes) brightest = std::max({brightest, s.emission[0], s.emission[1], s.emission[2]});
  for (const Light& l : scene.lights)
    if (l.area()) brightest = std::max({brightest, l.intensity[0], l.intensity[1], l.intensity[2]});
  const double flip = brightest / estimates.count;
  const int nx = spread ? std::min(spread, gpu.width) : gpu.width,
            ny = spread ? std::min(spread, gpu.height) : gpu.height;
  TwinComparison c;
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      const int x = spread ? int((i + 0.5) * gpu.width / nx) : i, y = spread ? int((j + 0.5) * gpu.height / ny) : j;
      const auto stats = renderPixelStatsOnCpu(setup, x, y, estimates);
      const double twin[3] = {stats[0], stats[2], stats[4]};
      double worst = 0;
      for (int k = 0; k < 3; ++k) {
        const double d = std::abs(double(gpu.rgb[3 * (std::size_t(y) * gpu.width + x) + k]) - twin[k]);
        worst = std::max(worst, d / std::max(1.0, std::abs(twin[k])));
        c.maxDiff = std::max(c.maxDiff, d);
      }
      ++c.pixels;
      if (worst > 1e-4) ++(worst <= flip ? c.flips : c.mismatches);
    }
  return c;
}

}  // namespace stochspec
