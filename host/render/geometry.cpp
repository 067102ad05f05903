#include "render/geometry.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace stochspec {

Vec3 add(const Vec3& a, const Vec3& b) { return {a[0] + b[0], a[1] + b[1], a[2] + b[2]}; }
Vec3 sub(const Vec3& a, const Vec3& b) { return {a[0] - b[0], a[1] - b[1], a[2] - b[2]}; }
Vec3 scale(const Vec3& a, double s) { return {a[0] * s, a[1] * s, a[2] * s}; }
double dot(const Vec3& a, const Vec3& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
Vec3 cross(const Vec3& a, const Vec3& b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}
Vec3 normalized(const Vec3& a) { return scale(a, 1 / std::sqrt(dot(a, a))); }

CameraFrame cameraFrame(const Camera& c) {
  const Vec3 forward = normalized(sub(c.target, c.position));
  const Vec3 right = normalized(cross(forward, c.up));
  const Vec3 up = cross(right, forward);
  const double t = std::tan(c.fovY * std::numbers::pi / 360);
  return {c.position, scale(right, t * c.width / c.height), scale(up, t), forward};
}

double rayEpsilon(const Scene& scene) {
  return 1e-4 * std::max(1.0, std::sqrt(dot(sub(scene.camera.target, scene.camera.position),
                                            sub(scene.camera.target, scene.camera.position))));
}

std::array<Vec3, 2> basisAround(const Vec3& n) {
  const double sign = std::copysign(1.0, n[2]);
  const double a = -1 / (sign + n[2]), b = n[0] * n[1] * a;
  return {Vec3{1 + sign * n[0] * n[0] * a, sign * b, -sign * n[0]}, Vec3{b, sign + n[1] * n[1] * a, -n[1]}};
}

double lightArea(const Light& l) {
  if (l.kind == LightKind::disc) return std::numbers::pi * l.radius * l.radius;
  if (l.kind == LightKind::quad) {
    const Vec3 m = cross(l.edge1, l.edge2);
    return std::sqrt(dot(m, m));
  }
  return 0;
}

Vec3 lightNormal(const Light& l) { return l.kind == LightKind::quad ? normalized(cross(l.edge1, l.edge2)) : l.normal; }

std::array<Vec3, 2> lightAxes(const Light& l) {
  return l.kind == LightKind::quad ? std::array<Vec3, 2>{l.edge1, l.edge2} : basisAround(l.normal);
}

}  // namespace stochspec
