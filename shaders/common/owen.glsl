// Base-2 digit permutation for randomized low-discrepancy sets (bases 3 and up: samplers/sequence_point.glsl).
// CPU twin: host/samplers/cpu_samplers.cpp.
#ifndef STOCHSPEC_OWEN_GLSL
#define STOCHSPEC_OWEN_GLSL

// Base-2 nested uniform (Owen) scramble by hashing (Burley 2020, "Practical Hash-based Owen Scrambling"):
// on bit-reversed input, each step (adding, multiplying by odd numbers, x ^= x·even) changes a bit only as a
// function of lower bits, i.e. of the more significant digits of the original value — Owen's tree.
uint owenBase2(uint x, uint seed) {
  x = bitfieldReverse(x);
  x ^= x * 0x3d20adeau;
  x += seed;
  x *= (seed >> 16) | 1u;
  x ^= x * 0x05526c56u;
  x ^= x * 0x53a22864u;
  return bitfieldReverse(x);
}

#endif
