#version 460
#extension GL_GOOGLE_include_directive : require
// Direct lighting of an analytic scene, one invocation per pixel, simulating only the effects the scene calls for:
// each effect is a specialization constant, and an effect that is off compiles out together with its sampling
// domain. CPU twin: host/render/cpu_render.cpp.
#extension GL_EXT_shader_explicit_arithmetic_types_int64 : require
#extension GL_EXT_shader_explicit_arithmetic_types_float64 : require
#include "shared.h"
#include "render_shared.h"
#include "rng.glsl"
#include "fixed_point.glsl"
#include "phase.glsl"
#include "exact_math.glsl"
#include "owen.glsl"
#include "../samplers/stratified_point.glsl"
#include "../samplers/sequence_point.glsl"

layout(local_size_x = 8, local_size_y = 8) in;
layout(constant_id = 0) const bool kAntialias = true;
layout(constant_id = 1) const bool kDefocus = false;
layout(constant_id = 2) const bool kSoftShadows = false;
layout(constant_id = 3) const bool kMotion = false;

layout(push_constant) uniform Push { RenderPush push; };
layout(std430, binding = 0) readonly buffer Params { RenderParams p; };
layout(std430, binding = 1) readonly buffer Domains { DomainParams domains[kDomains]; };
layout(std430, binding = 2) readonly buffer Shapes { GpuShape shapes[]; };
layout(std430, binding = 3) readonly buffer Lights { GpuLight lights[]; };
layout(std430, binding = 4) readonly buffer Pool { uvec2 pool[]; };
// The estimates of one submission: its dispatch of slot s (one estimate of the band's rows) writes
// [s][row - row0][x][channel]; the host accumulates them (render/gpu_render.cpp).
layout(std430, binding = 5) writeonly buffer Values { float values[]; };

const float kPi = 3.14159265358979;

// Point e of the estimate order, of realization `realization` of domain d, as fixed point.
uvec2 domainPoint(uint d, uint realization, uint e) {
  DomainParams D = domains[d];
  uint j = D.shuffle != 0u ? permute(e, D.strategy.n, randomWords(D.strategy.seed, realization, kRealizationDraw, 8u).x)
                           : e;
  if (D.points == kPointsRandom) return randomWords(D.strategy.seed, realization, j, 0u).xy;
  if (D.points == kPointsStratified) return stratifiedPoint(D.strategy, j, realization);
  if (D.points == kPointsSequence)
    return uvec2(sequenceCoord(D.strategy, j, realization, D.dim0), sequenceCoord(D.strategy, j, realization, D.dim0 + 1u));
  uint set = randomWords(D.strategy.seed, realization, kRealizationDraw, 9u).x % D.poolSets;
  return pool[D.poolFirst + set * D.strategy.n + j];
}

// v/|v| from a correctly rounded sqrt and division: the driver's normalize (an approximate reciprocal square
// root and a Newton step on llvmpipe) gives different last bits on different CPUs.
vec3 unitVector(vec3 v) { return v / sqrt(dot(v, v)); }

vec2 unit2(uvec2 u) { return vec2(u) * 2.3283064365386963e-10; }

// Shirley–Chiu concentric map of the unit square onto the unit disc: keeps strata compact.
vec2 concentric(vec2 u) {
  vec2 o = 2.0 * u - 1.0;
  if (o.x == 0.0 && o.y == 0.0) return vec2(0.0);
  // θ = π/4·(o.y/o.x), or π/2 − π/4·(o.x/o.y): our own polynomial on |θ| ≤ π/4, since the driver's cos and sin
  // differ between CPUs in the last bits.
  if (abs(o.x) > abs(o.y)) return o.x * cosSinQuarter(0.25 * kPi * (o.y / o.x));
  return o.y * cosSinQuarter(0.25 * kPi * (o.x / o.y)).yx;
}

vec3 shapeOrigin(GpuShape s, float dt) {
  vec3 o = vec3(s.px, s.py, s.pz);
  if (kMotion) o += vec3(s.vx, s.vy, s.vz) * dt;
  return o;
}

// Ray parameter of the nearest hit of the plane through `c` with normal `n`, or −1.
float planeHit(vec3 c, vec3 n, vec3 o, vec3 d) {
  float denom = dot(n, d);
  return denom == 0.0 ? -1.0 : dot(n, c - o) / denom;
}

// Nearest hit in (eps, tMax) of shape s at shutter time dt, or tMax when there is none; n: its geometric normal.
float hitShape(GpuShape s, float dt, vec3 o, vec3 d, float tMax, out vec3 n) {
  vec3 c = shapeOrigin(s, dt);
  float eps = p.epsilon;
  if (s.kind == kShapeSphere) {
    vec3 oc = o - c;
    float b = dot(oc, d), disc = b * b - (dot(oc, oc) - s.radius * s.radius);
    if (disc < 0.0) return tMax;
    float root = sqrt(disc), t = -b - root;
    if (t <= eps) t = -b + root;
    if (t <= eps || t >= tMax) return tMax;
    n = (o + t * d - c) / s.radius;
    return t;
  }
  vec3 a = vec3(s.ax, s.ay, s.az);
  n = s.kind == kShapeQuad ? cross(a, vec3(s.bx, s.by, s.bz)) : a;
  float t = planeHit(c, n, o, d);
  if (t <= eps || t >= tMax) return tMax;
  vec3 q = o + t * d - c;
  if (s.kind == kShapeDisc) return dot(q, q) <= s.radius * s.radius ? t : tMax;
  vec3 b = vec3(s.bx, s.by, s.bz);
  float nn = dot(n, n), u = dot(cross(q, b), n) / nn, v = dot(cross(a, q), n) / nn;
  return u >= 0.0 && u <= 1.0 && v >= 0.0 && v <= 1.0 ? t : tMax;
}

// Nearest hit of an area light's surface, from either side (it emits on one: see radiance), or tMax.
float hitLight(GpuLight l, vec3 o, vec3 d, float tMax) {
  vec3 c = vec3(l.px, l.py, l.pz), n = vec3(l.nx, l.ny, l.nz);
  float t = planeHit(c, n, o, d);
  if (t <= p.epsilon || t >= tMax) return tMax;
  vec3 q = o + t * d - c;
  if (l.kind == kLightDisc) return dot(q, q) <= l.radius * l.radius ? t : tMax;
  vec3 a = vec3(l.ax, l.ay, l.az), b = vec3(l.bx, l.by, l.bz), m = cross(a, b);
  float mm = dot(m, m), u = dot(cross(q, b), m) / mm, v = dot(cross(a, q), m) / mm;
  return u >= 0.0 && u <= 1.0 && v >= 0.0 && v <= 1.0 ? t : tMax;
}

bool occluded(vec3 o, vec3 d, float tMax, float dt) {
  vec3 n;
  for (uint i = 0u; i < p.shapes; ++i)
    if (hitShape(shapes[i], dt, o, d, tMax, n) < tMax) return true;
  return false;
}

// Unoccluded contribution cosθ·cosθ'/r² · (area) of light point y with normal ny to surface point x, normal n.
vec3 lightTerm(vec3 x, vec3 n, vec3 y, vec3 ny, float dt) {
  vec3 w = y - x;
  float dist2 = dot(w, w), dist = sqrt(dist2);
  w /= dist;
  float cosX = dot(n, w), cosY = -dot(ny, w);
  if (cosX <= 0.0 || cosY <= 0.0) return vec3(0.0);
  if (occluded(x + p.epsilon * n, w, dist - 2.0 * p.epsilon, dt)) return vec3(0.0);
  return vec3(cosX * cosY / dist2);
}

// Irradiance-like sum over lights at x (times 1/π·albedo gives outgoing radiance).
vec3 direct(vec3 x, vec3 n, float dt, uint lightRealization) {
  vec3 sum = vec3(0.0);
  for (uint i = 0u; i < p.lights; ++i) {
    GpuLight l = lights[i];
    vec3 c = vec3(l.px, l.py, l.pz), le = vec3(l.r, l.g, l.b);
    if (l.kind == kLightPoint) {
      vec3 w = c - x;
      float dist2 = dot(w, w), dist = sqrt(dist2);
      w /= dist;
      float cosX = dot(n, w);
      if (cosX > 0.0 && !occluded(x + p.epsilon * n, w, dist - 2.0 * p.epsilon, dt)) sum += le * cosX / dist2;
      continue;
    }
    vec3 a = vec3(l.ax, l.ay, l.az), b = vec3(l.bx, l.by, l.bz), ny = vec3(l.nx, l.ny, l.nz);
    if (kSoftShadows) {
      vec3 estimate = vec3(0.0);
      for (uint k = 0u; k < p.lightSamples; ++k) {
        vec2 u = unit2(domainPoint(kDomainLight, lightRealization, k));
        vec3 y;
        if (l.kind == kLightDisc) {
          vec2 q = l.radius * concentric(u);
          y = c + q.x * a + q.y * b;
        } else {
          y = c + u.x * a + u.y * b;
        }
        estimate += lightTerm(x, n, y, ny, dt);
      }
      sum += le * l.area * estimate / float(p.lightSamples);
    } else {  // soft shadows off: the light acts as a point emitter at its centre
      vec3 y = l.kind == kLightDisc ? c : c + 0.5 * (a + b);
      sum += le * l.area * lightTerm(x, n, y, ny, dt);
    }
  }
  return sum;
}

vec3 radiance(vec3 o, vec3 d, float dt, uint lightRealization) {
  float tMax = 3.0e38, t;
  int nearest = -1;
  vec3 n, hitN = vec3(0.0);
  for (uint i = 0u; i < p.shapes; ++i) {
    t = hitShape(shapes[i], dt, o, d, tMax, n);
    if (t < tMax) {
      tMax = t;
      nearest = int(i);
      hitN = n;
    }
  }
  for (uint i = 0u; i < p.lights; ++i) {
    if (lights[i].kind == kLightPoint) continue;
    t = hitLight(lights[i], o, d, tMax);
    if (t < tMax) {
      tMax = t;
      nearest = -2 - int(i);
    }
  }
  if (nearest == -1) return vec3(p.backgroundR, p.backgroundG, p.backgroundB);
  if (nearest <= -2) {
    GpuLight l = lights[-2 - nearest];
    return dot(vec3(l.nx, l.ny, l.nz), d) < 0.0 ? vec3(l.r, l.g, l.b) : vec3(0.0);
  }
  GpuShape s = shapes[nearest];
  vec3 x = o + tMax * d;
  n = unitVector(hitN);
  if (dot(n, d) > 0.0) n = -n;
  vec3 albedo = vec3(s.albedoR, s.albedoG, s.albedoB);
  return vec3(s.emitR, s.emitG, s.emitB) + albedo / kPi * direct(x, n, dt, lightRealization);
}

void main() {
  uint x = gl_GlobalInvocationID.x, y = push.row0 + gl_GlobalInvocationID.y;
  if (x >= p.width || gl_GlobalInvocationID.y >= push.rows || y >= p.height) return;
  uint pixel = y * p.width + x;
  vec3 pos = vec3(p.posX, p.posY, p.posZ), right = vec3(p.rightX, p.rightY, p.rightZ);
  vec3 up = vec3(p.upX, p.upY, p.upZ), forward = vec3(p.forwardX, p.forwardY, p.forwardZ);
  uint e = push.estimate;
  vec2 film = kAntialias ? unit2(domainPoint(kDomainPixel, pixel, e)) : vec2(0.5);
  float sx = 2.0 * (float(x) + film.x) / float(p.width) - 1.0;
  float sy = 1.0 - 2.0 * (float(y) + film.y) / float(p.height);
  vec3 dir = forward + sx * right + sy * up;
  vec3 origin = pos;
  if (kDefocus) {
    vec2 l = p.aperture * concentric(unit2(domainPoint(kDomainLens, pixel, e)));
    origin = pos + l.x * unitVector(right) + l.y * unitVector(up);
    dir = pos + p.focusDistance * dir - origin;
  }
  float dt = kMotion ? p.shutterLength * unit2(domainPoint(kDomainTime, pixel, e)).x : 0.0;
  vec3 value = radiance(origin, unitVector(dir), dt, pixel * p.spp + e);
  uint at = 3u * ((push.slot * push.rows + gl_GlobalInvocationID.y) * p.width + x);
  for (uint c = 0u; c < 3u; ++c) values[at + c] = value[c];
}
