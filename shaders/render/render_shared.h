// Buffers and push constants of the renderer (render/render.comp), read by both GLSL and C++. Only 32-bit
// scalars, so std430 equals the C++ layout.
#ifndef STOCHSPEC_RENDER_SHARED_H
#define STOCHSPEC_RENDER_SHARED_H

#include "shared.h"

#ifdef __cplusplus
namespace stochspec::gpu {
#endif

// Sampling domains, in packing order: low-discrepancy strategies spend dimensions on them in this order.
SS_CONST uint kDomainPixel = 0u;  // 2D: position inside the pixel
SS_CONST uint kDomainLens = 1u;   // 2D: point on the thin lens
SS_CONST uint kDomainLight = 2u;  // 2D per visibility ray: point on an area light
SS_CONST uint kDomainTime = 3u;   // 1D: instant inside the shutter interval
SS_CONST uint kDomains = 4u;

// How a domain's points are made.
SS_CONST uint kPointsRandom = 0u;      // independent uniform coordinates
SS_CONST uint kPointsStratified = 1u;  // samplers/stratified_point.glsl (2D on a k×k grid; 1D with k = n)
SS_CONST uint kPointsSequence = 2u;    // samplers/sequence_point.glsl, dimensions dim0, dim0 + 1
SS_CONST uint kPointsPool = 3u;        // host-made sets (poisson), one picked per realization

// One domain: its points are realizations of n points of `strategy` (seed, n, k, family, scales).
// A pixel's estimates use one realization of the pixel, lens and time domains (n = samples per pixel); each
// estimate uses one realization of the light domain (n = visibility rays).
struct DomainParams {
  SamplerPush strategy;
  uint points;     // kPoints*
  uint dim0;       // first global dimension (sequences)
  uint shuffle;    // 1: sample e of the estimate order takes point π(e) (decorrelates independent domains)
  uint poolFirst;  // kPointsPool: first point in the pool buffer
  uint poolSets;   // kPointsPool: realizations in the pool
  uint pad0, pad1, pad2;
};

SS_CONST uint kShapeSphere = 0u;
SS_CONST uint kShapeQuad = 1u;
SS_CONST uint kShapeDisc = 2u;
SS_CONST uint kLightPoint = 0u;
SS_CONST uint kLightDisc = 1u;
SS_CONST uint kLightQuad = 2u;

// Position at time t = (px, py, pz) + (vx, vy, vz)·(t − shutter open).
struct GpuShape {
  uint kind;
  float px, py, pz;  // sphere, disc: centre; quad: corner
  float radius;      // sphere, disc
  float ax, ay, az;  // quad: edge 1; disc: unit normal
  float bx, by, bz;  // quad: edge 2
  float albedoR, albedoG, albedoB;
  float emitR, emitG, emitB;
  float vx, vy, vz;
};

// Area lights are sampled uniformly: disc: centre + radius·(concentric(u)·(a, b)); quad: corner + u·a + v·b.
struct GpuLight {
  uint kind;
  float px, py, pz;  // point: position; disc: centre; quad: corner
  float radius;
  float ax, ay, az;  // quad: edge 1; disc: unit tangent
  float bx, by, bz;  // quad: edge 2; disc: unit bitangent
  float nx, ny, nz;  // unit normal of the emitting side
  float r, g, b;     // point: intensity; area: radiance
  float area;
};

struct RenderParams {
  uint width, height;
  uint spp;           // estimates per pixel
  uint lightSamples;  // visibility rays per estimate and area light
  uint shapes, lights;
  float posX, posY, posZ;        // camera position
  float rightX, rightY, rightZ;  // image-plane axes scaled by tan(fov/2) (·aspect for right)
  float upX, upY, upZ;
  float forwardX, forwardY, forwardZ;
  float aperture, focusDistance;
  float shutterOpen, shutterLength;
  float backgroundR, backgroundG, backgroundB;
  float epsilon;  // ray offset against self-intersection, relative to the scene size
};

// One dispatch computes one estimate per pixel: lavapipe stops every loop of an invocation once the
// invocation's loops have taken 65 535 back-edges in all (docs/render.md), so an invocation must not loop over
// estimates. The host accumulates them (render/gpu_render.cpp).
struct RenderPush {
  uint row0;  // first image row of this dispatch
  uint rows;
  uint estimate;  // e: which estimate of each pixel
  uint slot;      // where in the value buffer this dispatch writes its rows' estimates
};

#ifdef __cplusplus
}  // namespace stochspec::gpu
#endif
#endif
