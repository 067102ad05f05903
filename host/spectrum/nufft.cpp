#include "spectrum/nufft.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <complex>
#include <cstdio>
#include <numbers>

#include "common/error.h"
#include "common/quadrature.h"
#include "shared.h"

namespace stochspec {
namespace {

// Piece j of the kernel as a function of x = 2s − 1 ∈ [−1, 1): z = (2j + 2s − w)/w.
double piece(int j, double x, int width, double beta) {
  const double s = (x + 1) / 2;
  return esKernel((2 * j + 2 * s - width) / width, beta);
}

// Monomial coefficients (lowest power first) of the degree-p Chebyshev interpolant of piece j.
std::vector<double> fitPiece(int j, int p, int width, double beta) {
  const int m = p + 1;
  std::vector<double> cheb(std::size_t(m), 0);
  for (int i = 0; i < m; ++i) {
    const double theta = std::numbers::pi * (i + 0.5) / m, f = piece(j, std::cos(theta), width, beta);
    for (int c = 0; c < m; ++c) cheb[std::size_t(c)] += f * std::cos(c * theta) * (c == 0 ? 1.0 : 2.0) / m;
  }
  // Σ c_k T_k(x) in monomials: T_{k+1} = 2x T_k − T_{k−1}.
  std::vector<double> out(std::size_t(m), 0), tPrev(std::size_t(m), 0), t(std::size_t(m), 0);
  tPrev[0] = 1;
  if (m > 1) t[1] = 1;
  for (int k = 0; k < m; ++k) {
    const std::vector<double>& tk = k == 0 ? tPrev : t;
    for (int c = 0; c < m; ++c) out[std::size_t(c)] += cheb[std::size_t(k)] * tk[std::size_t(c)];
    if (k >= 1 && k + 1 < m) {
      std::vector<double> next(std::size_t(m), 0);
      for (int c = 0; c + 1 < m; ++c) next[std::size_t(c + 1)] = 2 * t[std::size_t(c)];
      for (int c = 0; c < m; ++c) next[std::size_t(c)] -= tPrev[std::size_t(c)];
      tPrev = t, t = next;
    }
  }
  return out;
}

template <typename Real>
Real horner(const Real* c, int degree, Real x) {
  Real v = c[degree];
  for (int m = degree; m > 0; --m) v = v * x + c[m - 1];
  return v;
}

// The device's kernelValues (nufft_spread.comp): first cell and the w values, in Real.
template <typename Real>
std::uint32_t kernelValues(const NufftPlan& plan, const std::vector<Real>& coef, std::uint32_t u, Real* values) {
  const std::uint64_t t = std::uint64_t(u) * std::uint64_t(plan.fine) + (std::uint64_t(plan.fine) << 32) -
                          (std::uint64_t(plan.width) << 31);
  const auto i1 = std::uint32_t((t + 0xffffffffull) >> 32);
  const std::uint32_t sFixed = 0u - std::uint32_t(t & 0xffffffffull);
  const Real x = Real(sFixed) * Real(0x1p-31) - Real(1);
  for (int j = 0; j < plan.width; ++j) values[j] = horner(&coef[std::size_t(j) * (plan.degree + 1)], plan.degree, x);
  return i1;
}

template <typename Real>
std::vector<std::int64_t> spread(const NufftPlan& plan, const std::uint32_t* xy, int n) {
  const std::vector<Real> coef(plan.coef.begin(), plan.coef.end());
  const std::size_t nf = std::size_t(plan.fine);
  std::vector<std::int64_t> grid(nf * nf, 0);
  Real kx[gpu::kNufftMaxWidth], ky[gpu::kNufftMaxWidth];
  for (int j = 0; j < n; ++j) {
    const std::uint32_t x1 = kernelValues(plan, coef, xy[2 * j], kx), y1 = kernelValues(plan, coef, xy[2 * j + 1], ky);
    for (int jy = 0; jy < plan.width; ++jy)
      for (int jx = 0; jx < plan.width; ++jx) {
        const Real v = ky[jy] * kx[jx];
        const auto q = std::int64_t(std::nearbyint(std::ldexp(v, plan.scaleBits)));
        grid[((y1 + std::uint32_t(jy)) % nf) * nf + (x1 + std::uint32_t(jx)) % nf] += q;
      }
  }
  return grid;
}

// The Fourier transform of the kernel the device spreads with (the piecewise polynomial, not the ES kernel it
// approximates), so that the fit's error does not reach the deconvolution: Σ_j ∫₀¹ p_j(2s − 1) cos(2π ω d / nf)
// ds with d = j + s − w/2, Gauss–Legendre in fp64 (the polynomial is of degree ≤ 24; the cosine is smooth).
double polynomialKernelFourier(const NufftPlan& plan, double omega) {
  static std::vector<double> x, w;
  if (x.empty()) gaussLegendreRule(48, x, w);
  double sum = 0;
  for (int j = 0; j < plan.width; ++j)
    for (std::size_t i = 0; i < x.size(); ++i) {
      const double s = (x[i] + 1) / 2, d = j + s - plan.width / 2.0;
      sum += w[i] / 2 * horner(&plan.coef[std::size_t(j) * (plan.degree + 1)], plan.degree, x[i]) *
             std::cos(2 * std::numbers::pi * omega * d / plan.fine);
    }
  return sum;
}

// The cells σ = 1.25 needs beyond FINUFFT's width to hold 10ε on the hard cases (nufft.h).
constexpr int kExtraCells125 = 2;

bool sevenSmooth(int v) {
  for (const int p : {2, 3, 5, 7})
    while (v % p == 0) v /= p;
  return v == 1;
}

std::string shortNumber(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}

}  // namespace

int nufftWidth(double tolerance, Upsampling sigma) {
  const double w =
      sigma == Upsampling::fiveFourths
          ? std::ceil(std::log(1 / tolerance) / (std::numbers::pi * std::sqrt(1 - 1 / 1.25))) + kExtraCells125
          : std::ceil(std::log10(1 / tolerance)) + (tolerance >= kNufftMinTolerance32 ? 1 : 2);
  return w <= gpu::kNufftMaxWidth ? int(w) : 0;  // also 0 for a tolerance that is not a positive number
}

double nufftBeta(int width, Upsampling sigma) {
  return (sigma == Upsampling::fiveFourths ? 0.97 * std::numbers::pi * (1 - 1 / (2 * 1.25)) : 2.30) * width;
}

int nufftFineGrid(int k, int width, Upsampling sigma) {
  if (sigma == Upsampling::two) return std::max(2 * k, 2 * width);
  int nf = std::max((5 * k + 3) / 4, 2 * width);
  while (nf % 2 || !sevenSmooth(nf)) ++nf;
  return nf;
}

bool upsamplingReaches(Upsampling sigma, double tolerance, bool fp64) {
  return nufftWidth(tolerance, sigma) > 0 &&
         (fp64 || sigma != Upsampling::fiveFourths || tolerance >= kNufftMinTolerance125x32);
}

const char* upsamplingName(Upsampling u) {
  switch (u) {
    case Upsampling::two:
      return "2";
    case Upsampling::fiveFourths:
      return "1.25";
    default:
      return "auto";
  }
}

Upsampling parseUpsampling(const std::string& name) {
  for (Upsampling u : {Upsampling::automatic, Upsampling::two, Upsampling::fiveFourths})
    if (name == upsamplingName(u)) return u;
  throw Error(Exit::usage, "unknown upsampling '" + name + "' (known: 2, 1.25, auto)");
}

const char* methodName(Method m) {
  switch (m) {
    case Method::direct:
      return "direct";
    case Method::nufft:
      return "nufft";
    default:
      return "auto";
  }
}

Method parseMethod(const std::string& name) {
  for (Method m : {Method::direct, Method::nufft, Method::automatic})
    if (name == methodName(m)) return m;
  throw Error(Exit::usage, "unknown method '" + name + "' (known: direct, nufft, auto)");
}

double esKernel(double z, double beta) {
  if (std::abs(z) > 1) return 0;
  return std::exp(beta * (std::sqrt(1 - z * z) - 1));
}

double esKernelFourier(double omega, int width, double beta, int fine) {
  static std::vector<double> x, w;
  if (x.empty()) gaussLegendreRule(200, x, w);
  double sum = 0;
  for (std::size_t i = 0; i < x.size(); ++i)
    sum += w[i] * esKernel(x[i], beta) * std::cos(std::numbers::pi * omega * width * x[i] / fine);
  return sum * width / 2;
}

UpsamplingChoice chooseUpsampling(Upsampling asked, double tolerance, int k, int n, bool fp64, const CostModel& model) {
  if (asked != Upsampling::automatic) {
    if (!upsamplingReaches(asked, tolerance, fp64)) {
      const std::string why = fp64 ? "its kernel would be wider than " + std::to_string(gpu::kNufftMaxWidth) + " cells"
                                   : "in fp32 it stops at 1e-4";
      throw Error(Exit::usage, std::string("--upsampling ") + upsamplingName(asked) + " does not reach --tolerance " +
                                   shortNumber(tolerance) + " (" + why + "); use --upsampling 2 or auto");
    }
    return {asked, std::string("sigma = ") + upsamplingName(asked) + " asked for (--upsampling " +
                       upsamplingName(asked) + ")"};
  }
  UpsamplingChoice best;
  double bestMs = 0;
  bool found = false;  // σ = 2 reaches every tolerance allowed
  std::string estimates;
  for (const Upsampling sigma : {Upsampling::two, Upsampling::fiveFourths}) {
    if (!upsamplingReaches(sigma, tolerance, fp64)) {
      estimates += std::string(", sigma = ") + upsamplingName(sigma) + " does not reach eps";
      continue;
    }
    const int width = nufftWidth(tolerance, sigma);
    const int fine = nufftFineGrid(k, width, sigma);
    const double ms = nufftCostMs(model, fp64, n, fine, width);
    char buf[120];
    std::snprintf(buf, sizeof buf, "%ssigma = %s (nf = %d, w = %d) %.3g ms", estimates.empty() ? "" : ", ",
                  upsamplingName(sigma), fine, width, ms);
    estimates += buf;
    if (!found || ms < bestMs) best.upsampling = sigma, bestMs = ms, found = true;
  }
  best.why = std::string("sigma = ") + upsamplingName(best.upsampling) + ", the cheaper by the cost model (" +
             estimates + " per realization)";
  return best;
}

NufftPlan makeNufftPlan(double tolerance, int k, int n, bool fp64, Upsampling upsampling, const CostModel& model) {
  const double lowest = fp64 ? kNufftMinTolerance64 : kNufftMinTolerance32;
  if (!(tolerance >= lowest && tolerance <= 0.1))
    throw Error(Exit::usage, "--tolerance " + shortNumber(tolerance) + " is outside [" +
                                 (fp64 ? std::string("1e-12") : std::string("1e-6")) + ", 0.1] for the " +
                                 (fp64 ? "fp64" : "fp32 (use --precision fp64 below 1e-6)") + " NUFFT");
  if (k < 2 || k % 2) throw Error(Exit::usage, "the NUFFT needs an even grid K");
  NufftPlan plan;
  plan.tolerance = tolerance, plan.fp64 = fp64, plan.k = k;
  const UpsamplingChoice sigma = chooseUpsampling(upsampling, tolerance, k, n, fp64, model);
  plan.upsampling = sigma.upsampling, plan.upsamplingWhy = sigma.why;
  plan.width = nufftWidth(tolerance, plan.upsampling);
  plan.beta = nufftBeta(plan.width, plan.upsampling);
  plan.fine = nufftFineGrid(k, plan.width, plan.upsampling);
  // Each cell sums at most N kernel products of at most 1 (plus the fit's error): below 2⁶³ with room.
  plan.scaleBits = 61 - int(std::bit_width(std::uint32_t(std::max(n, 1) - 1)));
  // The lowest degree whose piecewise fit stays within ε/20 of the kernel (checked on a fine sample).
  for (plan.degree = plan.width + 1; plan.degree <= 24; ++plan.degree) {
    plan.coef.clear();
    double err = 0;
    for (int j = 0; j < plan.width; ++j) {
      const std::vector<double> c = fitPiece(j, plan.degree, plan.width, plan.beta);
      plan.coef.insert(plan.coef.end(), c.begin(), c.end());
      for (int i = 0; i <= 200; ++i) {
        const double x = -1 + 2.0 * i / 200;
        err = std::max(err, std::abs(horner(c.data(), plan.degree, x) - piece(j, x, plan.width, plan.beta)));
      }
    }
    if (err <= tolerance / 20) break;
  }
  plan.degree = std::min(plan.degree, 24);
  const int half = k / 2;
  plan.correction.resize(2 * std::size_t(half + 1));
  for (int w = 0; w <= half; ++w) {
    const double phi = polynomialKernelFourier(plan, w);
    plan.correction[std::size_t(w)] = 1 / (double(std::max(n, 1)) * phi);  // x: with 1/N
    plan.correction[std::size_t(half + 1 + w)] = 1 / phi;                  // y
  }
  return plan;
}

int nufftTileBits(int fine) {
  // A power of two per side, the coordinates' top bits; at least 1 (a shift by 32 is undefined in GLSL), at most
  // kNufftMaxTileBits.
  return std::clamp(int(std::bit_width(std::uint32_t(fine) / gpu::kNufftTileCells)) - 1, 1,
                    int(gpu::kNufftMaxTileBits));
}

std::uint32_t nufftTile(std::uint32_t x, std::uint32_t y, int bits) {
  return ((y >> (32 - bits)) << bits) | (x >> (32 - bits));
}

std::vector<std::int64_t> spreadCpu(const NufftPlan& plan, const std::uint32_t* xy, int n) {
  return plan.fp64 ? spread<double>(plan, xy, n) : spread<float>(plan, xy, n);
}

std::vector<double> nufftSpectrumCpu(const NufftPlan& plan, const std::uint32_t* xy, int n) {
  const std::vector<std::int64_t> grid = spreadCpu(plan, xy, n);
  const int nf = plan.fine, half = plan.k / 2, cols = 2 * half + 1;
  std::vector<std::complex<double>> twiddle(static_cast<std::size_t>(nf));
  for (int i = 0; i < nf; ++i) twiddle[std::size_t(i)] = std::polar(1.0, -2 * std::numbers::pi * i / nf);
  // Rows first: G[iy][c] = Σ_ix g[iy][ix] e^{−2πi ωx ix/nf}.
  std::vector<std::complex<double>> g(std::size_t(nf) * cols);
  for (int iy = 0; iy < nf; ++iy)
    for (int c = 0; c < cols; ++c) {
      std::complex<double> sum = 0;
      const int wx = c - half;
      for (int ix = 0; ix < nf; ++ix) {
        const std::int64_t q = grid[std::size_t(iy) * nf + ix];
        if (q) sum += std::ldexp(double(q), -plan.scaleBits) * twiddle[std::size_t(((wx * ix) % nf + nf) % nf)];
      }
      g[std::size_t(iy) * cols + c] = sum;
    }
  std::vector<double> out(2 * std::size_t(half + 1) * cols);
  for (int row = 0; row <= half; ++row)
    for (int c = 0; c < cols; ++c) {
      std::complex<double> sum = 0;
      const int wy = row - half;
      for (int iy = 0; iy < nf; ++iy)
        sum += g[std::size_t(iy) * cols + c] * twiddle[std::size_t(((wy * iy) % nf + nf) % nf)];
      sum *= plan.correction[std::size_t(std::abs(c - half))] * plan.correction[std::size_t(half + 1 - wy)];
      out[2 * (std::size_t(row) * cols + c)] = sum.real();
      out[2 * (std::size_t(row) * cols + c) + 1] = sum.imag();
    }
  return out;
}

ArithmeticChoice chooseNufftArithmetic(const std::string& precision, Upsampling asked, double tolerance, int k, int n,
                                       const CostModel& model) {
  if (precision != "exact32-acc64") {
    const bool fp64 = precision == "fp64";
    chooseUpsampling(asked, tolerance, k, n, fp64, model);  // throws for a σ that does not reach ε
    return {fp64, std::string(fp64 ? "fp64" : "fp32") + " (--precision " + precision + ")"};
  }
  ArithmeticChoice best;
  double bestMs = 0;
  bool found = false;
  std::string estimates;
  for (const bool fp64 : {false, true}) {
    const char* name = fp64 ? "fp64" : "fp32";
    if (asked != Upsampling::automatic && !upsamplingReaches(asked, tolerance, fp64)) {
      estimates += std::string(estimates.empty() ? "" : ", ") + name + " does not reach eps at this sigma";
      continue;
    }
    const UpsamplingChoice sigma = chooseUpsampling(asked, tolerance, k, n, fp64, model);
    const int width = nufftWidth(tolerance, sigma.upsampling);
    const double ms = nufftCostMs(model, fp64, n, nufftFineGrid(k, width, sigma.upsampling), width);
    char buf[100];
    std::snprintf(buf, sizeof buf, "%s%s at sigma = %s %.3g ms", estimates.empty() ? "" : ", ", name,
                  upsamplingName(sigma.upsampling), ms);
    estimates += buf;
    if (!found || ms < bestMs) best.fp64 = fp64, bestMs = ms, found = true;  // a tie keeps fp32
  }
  if (!found) chooseUpsampling(asked, tolerance, k, n, false, model);  // throws, naming σ and ε
  best.why = std::string(best.fp64 ? "fp64" : "fp32") +
             ", the cheaper arithmetic by the cost model in exact32-acc64 (" + estimates + " per realization)";
  return best;
}

MethodChoice chooseMethod(Method asked, int n, int k, double tolerance, const std::string& precision,
                          const CostModel& model, Upsampling upsampling) {
  if (asked == Method::direct) return {asked, "asked for (--method direct)"};
  const bool fp64 = chooseNufftArithmetic(precision, upsampling, tolerance, k, n, model).fp64;
  const UpsamplingChoice sigma = chooseUpsampling(upsampling, tolerance, k, n, fp64, model);
  if (asked == Method::nufft) return {asked, "asked for (--method nufft); " + sigma.why};
  const int width = nufftWidth(tolerance, sigma.upsampling);
  const double direct = directCostMs(model, precision, n, k),
               nufft = nufftCostMs(model, fp64, n, nufftFineGrid(k, width, sigma.upsampling), width);
  char buf[200];
  std::snprintf(buf, sizeof buf, "cost model: direct %.3g ms, nufft (sigma = %s, w = %d, %s) %.3g ms per realization; ",
                direct, upsamplingName(sigma.upsampling), width, fp64 ? "fp64" : "fp32", nufft);
  return {nufft < direct ? Method::nufft : Method::direct, buf + model.source};
}

}  // namespace stochspec
