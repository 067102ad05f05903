// host/common/exact_math.h against the C library and exact arithmetic: the device's own elementary functions
// (shaders/common/exact_math.glsl computes the same bits) are accurate, not only reproducible.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>
#include <vector>

#include "common/exact_math.h"
#include "common/rng.h"

namespace stochspec {
namespace {

// Words that reach the edges of every reduction: 0, the top, powers of two, the 4/3 threshold, and hashes.
std::vector<std::uint32_t> testWords() {
  std::vector<std::uint32_t> w = {0u, 1u, 2u, 3u, 0x7fffffffu, 0x80000000u, 0x80000001u, 0xfffffffeu, 0xffffffffu};
  for (int b = 0; b < 32; ++b) w.insert(w.end(), {1u << b, (1u << b) - 1u, (1u << b) + 1u});
  for (int d = -4; d <= 4; ++d) w.push_back(std::uint32_t(0x55555555 + d));  // m near 4/3
  for (std::uint32_t i = 0; i < 20000; ++i) w.push_back(randomWords(7, i, 0, 0)[0]);
  return w;
}

double ulpsApart(double got, double want) {
  return std::abs(got - want) / (std::nextafter(std::abs(want), INFINITY) - std::abs(want));
}

TEST(ExactMath, RoundHalfEvenIsNearestEvenAtTiesAndAboveTwoToThe24) {
  // The cases llvmpipe's fallback gets wrong: ties (it rounds them toward zero) and |x| > 2²⁴ (returned unrounded).
  const double cases[] = {0.0,           -0.0,          0.49999999999999994,
                          0.5,           1.5,           2.5,
                          -0.5,          -1.5,          -2.5,
                          16777216.5,    16777217.5,    -16777218.5,
                          0x1p52 + 1,    -0x1p52 - 3.0, 0x1p61,
                          1234567890.49, -9.875e17,     4503599627370495.5};
  for (double x : cases) EXPECT_EQ(roundHalfEven(x), std::llrint(x)) << x;
  for (std::uint32_t i = 0; i < 100000; ++i) {
    const auto w = randomWords(3, i, 0, 0);
    const double x = std::ldexp(double(std::int32_t(w[0])), int(w[1] % 40) - 20) + (w[2] % 2 ? 0.5 : 0.0);
    ASSERT_EQ(roundHalfEven(x), std::llrint(x)) << x;
  }
}

TEST(ExactMath, LnOpenUnitIsWithinTwoUlpsOfLog) {
  double worst = 0;
  for (std::uint32_t w : testWords()) {
    const long double u = (static_cast<long double>(w) + 0.5L) * 0x1p-32L;
    worst = std::max(worst, ulpsApart(lnOpenUnit(w), double(std::log(u))));
  }
  EXPECT_LE(worst, 2.0);
}

TEST(ExactMath, SqrtPositiveIsWithinOneUlp) {
  double worst = 0;
  for (std::uint32_t i = 0; i < 100000; ++i) {
    const double x =
        std::exp(std::log(1e-12) + (std::log(100.0) - std::log(1e-12)) * openUnit(randomWords(5, i, 0, 0)[0]));
    worst = std::max(worst, ulpsApart(sqrtPositive(x), std::sqrt(x)));
  }
  EXPECT_LE(worst, 1.0);
  EXPECT_EQ(sqrtPositive(4.0), 2.0);
}

TEST(ExactMath, CosSinTurnsIsWithinTwoUlpsOfOne) {
  double worst = 0;
  for (std::uint32_t p : testWords()) {
    const long double theta = 2 * std::numbers::pi_v<long double> * static_cast<long double>(p) * 0x1p-32L;
    const auto [c, s] = cosSinTurns64(p);
    worst = std::max({worst, std::abs(c - double(std::cos(theta))), std::abs(s - double(std::sin(theta)))});
  }
  EXPECT_LE(worst, 2 * std::numeric_limits<double>::epsilon());
  EXPECT_EQ(cosSinTurns64(0)[0], 1.0);
  EXPECT_EQ(cosSinTurns64(0)[1], 0.0);
  EXPECT_EQ(cosSinTurns64(0x40000000u)[0], 0.0);  // a quarter turn exactly
}

TEST(ExactMath, GaussianPairIsBoxMuller) {
  for (std::uint32_t i = 0; i < 1000; ++i) {
    const auto w = randomWords(11, i, 0, 0);
    const double radius = std::sqrt(-2 * std::log(openUnit(w[0])));
    const double angle = 2 * std::numbers::pi * double(w[1]) * 0x1p-32;
    const auto [gx, gy] = gaussianPair64(w[0], w[1]);
    EXPECT_NEAR(gx, radius * std::cos(angle), 1e-14);
    EXPECT_NEAR(gy, radius * std::sin(angle), 1e-14);
  }
}

}  // namespace
}  // namespace stochspec
