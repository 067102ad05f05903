// Digit permutations for randomized low-discrepancy sets. CPU twin: host/samplers/cpu_samplers.cpp.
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

// Base-3 Owen scramble of the radical inverse of i with kBase3Digits digits: digit d is permuted by one of
// the six permutations of {0, 1, 2}, chosen by a hash of (seed, d, the digits before it).
const uint kBase3Digits = 20u;  // 3²⁰ < 2³²: numerators fit in uint32
uint permute3(uint digit, uint choice) {
  // The six permutations of {0, 1, 2}, packed two bits per image.
  const uint table[6] = uint[6](0x24u, 0x18u, 0x21u, 0x09u, 0x12u, 0x06u);
  return (table[choice] >> (2u * digit)) & 3u;
}

#endif
