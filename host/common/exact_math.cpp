#include "common/exact_math.h"

#include <bit>

// Built with -ffp-contract=off (CMakeLists.txt): a fused multiply-add would round once where the shader rounds
// twice.
namespace stochspec {

std::int64_t roundHalfEven(double x) {
  const auto bits = std::bit_cast<std::uint64_t>(x);
  const int biased = int((bits >> 52) & 0x7ff);
  if (biased < 1022) return 0;  // |x| < ½
  const std::uint64_t mantissa = (bits & ((std::uint64_t(1) << 52) - 1)) | (std::uint64_t(1) << 52);
  const int shift = 1075 - biased;  // |x| = mantissa · 2^−shift
  std::uint64_t magnitude;
  if (shift <= 0) {
    magnitude = mantissa << -shift;
  } else {
    magnitude = mantissa >> shift;
    const std::uint64_t rest = mantissa - (magnitude << shift), tie = std::uint64_t(1) << (shift - 1);
    if (rest > tie || (rest == tie && (magnitude & 1) != 0)) magnitude += 1;
  }
  return bits >> 63 ? -std::int64_t(magnitude) : std::int64_t(magnitude);
}

double lnOpenUnit(std::uint32_t w) {
  // ln(1 + f)/f on [−1/3, 1/3], degree 22, highest first (shaders/common/exact_math.glsl has the same list).
  static constexpr double kCoeffs[23] = {0.08026834214620161,
                                         -0.08373260231096642,
                                         0.03622830559986007,
                                         -0.03815220754919784,
                                         0.05453355182757764,
                                         -0.057533550809073984,
                                         0.05862841738801165,
                                         -0.06229710708506344,
                                         0.06667957333928054,
                                         -0.07144199204062428,
                                         0.07692252088767666,
                                         -0.08333275517949473,
                                         0.09090910622813178,
                                         -0.10000001592797418,
                                         0.11111111085403497,
                                         -0.12499999973271024,
                                         0.14285714285953424,
                                         -0.16666666666915303,
                                         0.19999999999998974,
                                         -0.24999999999998934,
                                         0.33333333333333337,
                                         -0.5,
                                         1.0};
  const double v = double(w) * 2.0 + 1.0;  // exact: below 2³³
  const auto bits = std::bit_cast<std::uint64_t>(v);
  int e = int(bits >> 52) - 1023;
  double m = std::bit_cast<double>((bits & ((std::uint64_t(1) << 52) - 1)) | (std::uint64_t(1023) << 52));
  if (m >= 1.3333333333333333) {
    m *= 0.5;
    e += 1;
  }
  const double f = m - 1.0;
  double poly = kCoeffs[0];
  for (int i = 1; i < 23; ++i) poly = poly * f + kCoeffs[i];
  const double k = double(e - 33);
  return k * 6.93147180369123816490e-01 + (k * 1.90821492927058770002e-10 + f * poly);
}

double sqrtPositive(double x) {
  const auto high = std::uint32_t(std::bit_cast<std::uint64_t>(x) >> 32);
  double y = std::bit_cast<double>(std::uint64_t(0x5fe6eb50u - (high >> 1)) << 32);
  for (int i = 0; i < 4; ++i) y = y * (1.5 - 0.5 * x * y * y);
  const double s = x * y;
  return s + 0.5 * y * (x - s * s);
}

std::array<double, 2> cosSinTurns64(std::uint32_t p) {
  const std::uint32_t q = (p + 0x20000000u) >> 30;
  const auto rem = std::int32_t(p - (q << 30));
  const double a = double(rem) * 1.4629180792671596811e-9;  // 2π·2⁻³²
  const double a2 = a * a;
  double s = 1.0 / 355687428096000.0;  // 1/17!
  s = 1.0 / 1307674368000.0 - a2 * s;  // 1/15!
  s = 1.0 / 6227020800.0 - a2 * s;
  s = 1.0 / 39916800.0 - a2 * s;
  s = 1.0 / 362880.0 - a2 * s;
  s = 1.0 / 5040.0 - a2 * s;
  s = 1.0 / 120.0 - a2 * s;
  s = 1.0 / 6.0 - a2 * s;
  s = a * (1.0 - a2 * s);
  double c = 1.0 / 6402373705728000.0;  // 1/18!
  c = 1.0 / 20922789888000.0 - a2 * c;  // 1/16!
  c = 1.0 / 87178291200.0 - a2 * c;
  c = 1.0 / 479001600.0 - a2 * c;
  c = 1.0 / 3628800.0 - a2 * c;
  c = 1.0 / 40320.0 - a2 * c;
  c = 1.0 / 720.0 - a2 * c;
  c = 1.0 / 24.0 - a2 * c;
  c = 0.5 - a2 * c;
  c = 1.0 - a2 * c;
  switch (q & 3) {
    case 0:
      return {c, s};
    case 1:
      return {-s, c};
    case 2:
      return {-c, -s};
    default:
      return {s, -c};
  }
}

std::array<double, 2> gaussianPair64(std::uint32_t w0, std::uint32_t w1) {
  const double radius = sqrtPositive(-2.0 * lnOpenUnit(w0));
  const auto [c, s] = cosSinTurns64(w1);
  return {radius * c, radius * s};
}

}  // namespace stochspec
