#include "render/geometry.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace stochspec {

CameraFrame cameraFrame(const Camera& c) {
  const Vec3 forward = glm::normalize(c.target - c.position);
  const Vec3 right = glm::normalize(glm::cross(forward, c.up));
  const Vec3 up = glm::cross(right, forward);
  const double t = std::tan(c.fovY * std::numbers::pi / 360);
  return {c.position, right * (t * c.width / c.height), up * t, forward};
}

double rayEpsilon(const Scene& scene) {
  return 1e-4 * std::max(1.0, glm::length(scene.camera.target - scene.camera.position));
}

std::array<Vec3, 2> basisAround(const Vec3& n) {
  const double sign = std::copysign(1.0, n[2]);
  const double a = -1 / (sign + n[2]), b = n[0] * n[1] * a;
  return {Vec3{1 + sign * n[0] * n[0] * a, sign * b, -sign * n[0]}, Vec3{b, sign + n[1] * n[1] * a, -n[1]}};
}

double lightArea(const Light& l) {
  if (l.kind == LightKind::disc) return std::numbers::pi * l.radius * l.radius;
  if (l.kind == LightKind::quad) {
    return glm::length(glm::cross(l.edge1, l.edge2));
  }
  return 0;
}

Vec3 lightNormal(const Light& l) {
  return l.kind == LightKind::quad ? glm::normalize(glm::cross(l.edge1, l.edge2)) : l.normal;
}

std::array<Vec3, 2> lightAxes(const Light& l) {
  return l.kind == LightKind::quad ? std::array<Vec3, 2>{l.edge1, l.edge2} : basisAround(l.normal);
}

}  // namespace stochspec
