// Analytic scenes for the renderer (experiments/scenes/*.toml): a thin-lens camera with a shutter, spheres,
// quads and discs with diffuse albedo and emission, point and area lights, and linear motion per shape.
#pragma once

#include <glm/vec3.hpp>
#include <string>
#include <vector>

namespace stochspec {

using Vec3 = glm::dvec3;  // fp64: the scene as the CPU twin sees it (the device gets fp32 copies)

struct Camera {
  Vec3 position{0, 0, 0}, target{0, 0, -1}, up{0, 1, 0};
  double fovY = 40;                          // vertical field of view, degrees
  int width = 0, height = 0;                 // image size in pixels
  double apertureRadius = 0;                 // thin-lens radius; 0 is a pinhole
  double focusDistance = 1;                  // distance along the view axis of the plane in focus
  double shutterOpen = 0, shutterClose = 0;  // the shutter interval [open, close]
  bool antialias = true;                     // false: every estimate goes through the pixel centre
};

enum class ShapeKind { sphere, quad, disc };

// Linear motion: the shape's position at time t is its rest position + velocity·(t − shutterOpen).
struct Shape {
  ShapeKind kind = ShapeKind::sphere;
  Vec3 center{0, 0, 0};                 // sphere, disc: centre; quad: one corner
  double radius = 0;                    // sphere, disc
  Vec3 edge1{0, 0, 0}, edge2{0, 0, 0};  // quad: the two edges from the corner
  Vec3 normal{0, 1, 0};                 // disc: unit normal
  Vec3 albedo{0, 0, 0}, emission{0, 0, 0};
  Vec3 velocity{0, 0, 0};  // world units per unit of shutter time
  std::string name;        // for messages; "shape N" when the file gives none
  long line = 0;           // where the file defines it
};

enum class LightKind { point, disc, quad };

// Area lights are one-sided emitters facing along `normal` (disc) or edge1 × edge2 (quad); they are also seen
// by the camera. Point lights have intensity (power per solid angle) and are invisible.
struct Light {
  LightKind kind = LightKind::point;
  Vec3 position{0, 0, 0};               // point: position; disc: centre; quad: one corner
  double radius = 0;                    // disc
  Vec3 edge1{0, 0, 0}, edge2{0, 0, 0};  // quad
  Vec3 normal{0, -1, 0};                // disc: unit normal (the emitting side)
  Vec3 intensity{0, 0, 0};              // point: W/sr; area: radiance
  long line = 0;
  bool area() const { return kind != LightKind::point; }
};

struct Scene {
  std::string file, name;
  Camera camera;
  std::vector<Shape> shapes;
  std::vector<Light> lights;
  Vec3 background{0, 0, 0};  // radiance of rays that hit nothing
  int lightSamples = 1;      // visibility rays per estimate for area lights (16 in the paper's Fig 8)
};

// Reads and validates a scene file. Unknown keys, bad values (negative radius, zero-size image, zero-length
// normal, …) and a missing camera are Error(Exit::usage) with `file:line`; unreadable or malformed TOML is
// Error(Exit::input). Nothing is rendered before this succeeds.
Scene loadScene(const std::string& file);

}  // namespace stochspec
