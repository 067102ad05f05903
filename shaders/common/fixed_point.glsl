// Fixed-point coordinates u = floor(x·2³²) on the unit torus: stratum arithmetic is exact in 64-bit integers.
#ifndef STOCHSPEC_FIXED_POINT_GLSL
#define STOCHSPEC_FIXED_POINT_GLSL

// floor((i + t·2⁻³²)/strata · 2³²): a point at fraction t of stratum i.
uint inStratum(uint i, uint t, uint strata) { return uint(((uint64_t(i) << 32) | uint64_t(t)) / uint64_t(strata)); }

// floor((i + ½)/strata · 2³²): the centre of stratum i.
uint centre(uint i, uint strata) { return uint((uint64_t(2u * i + 1u) << 31) / uint64_t(strata)); }

#endif
