// Index-based strategies, one coordinate at a time: coordinate `dim` of point j of a realization. Dimensions 0
// and 1 are the 2D sets of samplers/sequences.comp; higher dimensions continue each sequence (the renderer packs
// its sampling domains into them). Each realization draws fresh scrambling seeds per dimension.
// CPU twin: host/samplers/cpu_samplers.cpp. Needs rng.glsl, owen.glsl and fixed_point.glsl.
#ifndef STOCHSPEC_SEQUENCE_POINT_GLSL
#define STOCHSPEC_SEQUENCE_POINT_GLSL

// kSequenceDims, the Sobol direction numbers (kSobolS, kSobolA, kSobolM), the Halton bases (kPrimes) and the
// base-3 digit permutations: generated from samplers/sequence_tables.txt, as the CPU twin's.
#include "sequence_tables.glsl"

// Point j of Sobol dimension d (d < kSequenceDims), unscrambled: the XOR of direction numbers v_k = m_k·2^(32−k)
// over the set bits of j, m_k from the recurrence m_k = ⊕_{i<s} 2^i a_i m_{k−i} ⊕ 2^s m_{k−s} ⊕ m_{k−s}.
uint sobol(uint j, uint d) {
  if (d == 0u) return bitfieldReverse(j);
  uint s = kSobolS[d], a = kSobolA[d];
  uint m[32];
  uint r = 0u;
  for (uint k = 0u; k < 32u && (j >> k) != 0u; ++k) {
    if (k < s) {
      m[k] = kSobolM[d][k];
    } else {
      uint mk = m[k - s] ^ (m[k - s] << s);
      for (uint i = 1u; i < s; ++i)
        if (((a >> (s - 1u - i)) & 1u) != 0u) mk ^= m[k - i] << i;
      m[k] = mk;
    }
    if (((j >> k) & 1u) != 0u) r ^= m[k] << (31u - k);
  }
  return r;
}

// Matoušek's random linear scrambling and a digital shift: output digit p (bit 31 − p) is digit p of x plus a
// random GF(2) combination of the more significant digits (unit lower-triangular matrix: nets stay nets).
uint linearScramble(uint x, uint seed) {
  uint y = 0u;
  for (uint block = 0u; block < 8u; ++block) {
    uvec4 rows = randomWords(seed, block, kRealizationDraw, 0u);
    for (uint i = 0u; i < 4u; ++i) {
      uint p = 4u * block + i, bit = 1u << (31u - p);
      uint row = (rows[i] & ~(2u * bit - 1u)) | bit;
      y |= (uint(bitCount(x & row)) & 1u) << (31u - p);
    }
  }
  return y ^ randomWords(seed, 8u, kRealizationDraw, 0u).x;
}

// Digit `digit` under permutation `choice` of {0, 1, 2} (kBase3Permutations packs p_i at bit 2i).
uint permute3(uint digit, uint choice) { return (kBase3Permutations[choice] >> (2u * digit)) & 3u; }

// Owen-scrambled radical inverse of i in base 3 with kBase3Digits digits, as fixed point floor(x·2³²): digit d is
// permuted by one of the six permutations of {0, 1, 2}, chosen by a hash of (seed, d, the digits before it).
uint halton3(uint i, uint seed) {
  uint rest = i, prefix = 0u, numerator = 0u;
  for (uint d = 0u; d < kBase3Digits; ++d) {
    uint digit = rest % 3u;
    rest /= 3u;
    numerator = numerator * 3u + permute3(digit, pcg4d(uvec4(seed, d, prefix, 3u)).x % 6u);
    prefix = prefix * 3u + digit;
  }
  return uint((uint64_t(numerator) << 32) / uint64_t(kBase3Power));
}

// A pseudo-random permutation of [0, l) (Kensler 2013, "Correlated Multi-Jittered Sampling"): a hash
// bijection on the next power of two, cycle-walked into range.
uint permute(uint i, uint l, uint seed) {
  uint w = l - 1u;
  w |= w >> 1; w |= w >> 2; w |= w >> 4; w |= w >> 8; w |= w >> 16;
  do {
    i ^= seed; i *= 0xe170893du; i ^= seed >> 16; i ^= (i & w) >> 4; i ^= seed >> 8; i *= 0x0929eb3fu;
    i ^= seed >> 23; i ^= (i & w) >> 1; i *= 1u | seed >> 27; i *= 0x6935fa69u; i ^= (i & w) >> 11;
    i *= 0x74dcb303u; i ^= (i & w) >> 2; i *= 0x9e501cc3u; i ^= (i & w) >> 2; i *= 0xc860a3dfu;
    i &= w; i ^= i >> 5;
  } while (i >= l);
  return (i + seed) % l;
}

// Owen-scrambled radical inverse of i in a base b ≥ 5 with as many digits as b^digits < 2³² allows: digit d is
// permuted by a hash permutation of [0, b) chosen by (seed, d, the digits before it).
uint radicalInverse(uint i, uint b, uint seed) {
  uint rest = i, prefix = 0u;
  uint64_t numerator = 0ul, scale = 1ul;
  for (uint d = 0u; scale * b <= 4294967296ul; ++d) {
    uint digit = rest % b;
    rest /= b;
    numerator = numerator * b + permute(digit, b, pcg4d(uvec4(seed, d, prefix, b)).x);
    prefix = prefix * b + digit;
    scale *= b;
  }
  return uint((numerator << 32) / scale);
}

// Owen-scrambled Halton coordinate in base kPrimes[d].
uint haltonCoord(uint j, uint d, uint seed) {
  if (d == 0u) return owenBase2(bitfieldReverse(j), seed);
  if (d == 1u) return halton3(j, seed);
  return radicalInverse(j, kPrimes[d], seed);
}

// Scrambling seed of dimension d: dimensions 0, 1 use draws x, y of block 1, higher ones x, y of later blocks.
uint scrambleSeed(uvec4 block, uint d) { return d % 2u == 0u ? block.x : block.y; }

uint sequenceCoord(SamplerPush p, uint j, uint realization, uint d) {
  uvec4 seeds = randomWords(p.seed, realization, kRealizationDraw, 1u + d / 2u);
  uint seed = scrambleSeed(seeds, d);
  if (p.family == kFamilySobolOwen) return owenBase2(sobol(j, d), seed);
  if (p.family == kFamilySobol) return sobol(j + realization * p.n, d);  // successive blocks of the sequence
  if (p.family == kFamilySobolSkip) return sobol(j + randomWords(p.seed, realization, kRealizationDraw, 1u).x, d);
  if (p.family == kFamilySobolShift) return sobol(j, d) ^ seed;
  if (p.family == kFamilySobolLinear) return linearScramble(sobol(j, d), seed);
  if (p.family == kFamilyHalton) return haltonCoord(j, d, seed);
  if (p.family == kFamilyHammersley)
    return d == 0u ? owenBase2(uint((uint64_t(j) << 32) / uint64_t(p.n)), seed) : haltonCoord(j, d - 1u, seed);
  if (p.family == kFamilyLhs) {  // stratum π_d(j) jittered, π_0 the identity, π_d for d ≥ 1 drawn per realization
    uint t = randomWords(p.seed, realization, j, d / 4u)[d % 4u];
    uint stratum = d == 0u ? j : permute(j, p.n, d % 2u == 1u ? seeds.z : seeds.w);
    return inStratum(stratum, t, p.n);
  }
  return kUnknownFamilyWord;
}

#endif
