// The CPU twins of shaders/common/exact_math.glsl, operation for operation: elementary functions made only of
// integer arithmetic and correctly rounded fp64 add and multiply, so the device and this code agree bit for bit
// on every machine (docs/determinism.md). Each is also tested against the C library (tests/test_exact_math.cpp).
#pragma once

#include <array>
#include <cstdint>

namespace stochspec {

// x rounded to the nearest integer, ties to even, for |x| < 2⁶².
std::int64_t roundHalfEven(double x);

// ln((w + ½)·2⁻³²); within 1.4 ulp of ln.
double lnOpenUnit(std::uint32_t w);

// √x for normal x > 0; within 1 ulp.
double sqrtPositive(double x);

// (cos 2πp/2³², sin 2πp/2³²).
std::array<double, 2> cosSinTurns64(std::uint32_t p);

// Two independent N(0, 1) numbers from two uniform words (Box–Muller).
std::array<double, 2> gaussianPair64(std::uint32_t w0, std::uint32_t w1);

}  // namespace stochspec
