// Quantities derived from a scene that the render shader and its CPU twin both use, computed once in fp64.
#pragma once

#include <array>
#include <glm/geometric.hpp>

#include "render/scene.h"

namespace stochspec {

// The camera's image-plane axes: a ray through film point (sx, sy) ∈ [−1, 1]² leaves along
// forward + sx·right + sy·up, right and up scaled by tan(fov/2) (right also by the aspect ratio).
struct CameraFrame {
  Vec3 position, right, up, forward;
};
CameraFrame cameraFrame(const Camera& camera);

// Ray offset against self-intersection: 1e-4 of the camera's distance to its target (at least 1e-4).
double rayEpsilon(const Scene& scene);

// Unit tangent and bitangent completing unit normal n to a right-handed basis (Duff et al. 2017).
std::array<Vec3, 2> basisAround(const Vec3& n);

double lightArea(const Light& light);
Vec3 lightNormal(const Light& light);  // unit normal of the emitting side
// An area light's tangent axes as the shader samples it: disc: basisAround(normal); quad: its edges.
std::array<Vec3, 2> lightAxes(const Light& light);

}  // namespace stochspec
