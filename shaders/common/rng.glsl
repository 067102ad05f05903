// Counter-based random numbers: pcg4d (Jarzynski & Olano, "Hash Functions for GPU Rendering", JCGT 2020).
// A pure function of (seed, realization, sample, dimension block): no state, identical on CPU (host/common/rng.h).
#ifndef STOCHSPEC_RNG_GLSL
#define STOCHSPEC_RNG_GLSL

uvec4 pcg4d(uvec4 v) {
  v = v * 1664525u + 1013904223u;
  v.x += v.y * v.w; v.y += v.z * v.x; v.z += v.x * v.y; v.w += v.y * v.z;
  v ^= v >> 16u;
  v.x += v.y * v.w; v.y += v.z * v.x; v.z += v.x * v.y; v.w += v.y * v.z;
  return v;
}

// Four independent 32-bit words for dimensions 4·block … 4·block + 3.
uvec4 randomWords(uint seed, uint realization, uint index, uint block) {
  return pcg4d(uvec4(seed, realization, index, block));
}

#endif
