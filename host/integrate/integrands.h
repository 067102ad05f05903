// Integrands over the unit square with analytic reference integrals: the paper's test cases I–III, the zone
// plate of Figure 10, band-limited trigonometric polynomials (for eq 3–5) and a Gaussian. Each instance is
// drawn from the counter-based random numbers, so (family, seed, instance) names it everywhere.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace stochspec {

enum class IntegrandFamily { occlusion, constant, linear, zonePlate, trig, gauss };

// "I", "II", "III", "zoneplate", "trig", "gauss". Throws Error(Exit::usage) for anything else.
IntegrandFamily parseIntegrandFamily(const std::string& name);
std::string integrandName(IntegrandFamily family);

// Fixed-point units of triangle vertices: coordinates are integers in [0, 2³⁰] (the corners are 0 and 2³⁰).
inline constexpr std::int64_t kVertexScale = std::int64_t(1) << 30;

struct Triangle {
  std::int64_t ax, ay, bx, by, cx, cy;  // counter-clockwise
  double wa, wb, wc;                    // weights at a, b, c (piecewise constant: all equal)
};

struct TrigTerm {
  int wx, wy;
  double a, b;  // a cos 2πω·x + b sin 2πω·x
};

struct IntegrandParams {
  double zoneK = 32;       // zone plate: f = ½(1 + cos(2πκ|x − c|²)), κ in turns per unit r²
  int trigBand = 16;       // trig: frequencies in [−B, B]², the first three on (B, 0), (0, B), (B, B)
  int trigTerms = 12;      // trig: number of cosine/sine pairs
  int delaunayPoints = 8;  // test cases II/III: random vertices besides the four corners
};

struct Integrand {
  IntegrandFamily family = IntegrandFamily::occlusion;
  std::uint32_t seed = 0, instance = 0;
  std::vector<Triangle> triangles;  // I, II, III
  std::vector<TrigTerm> terms;      // trig
  double c0 = 0;                    // trig: constant term
  double cx = 0.5, cy = 0.5;        // zone plate and Gaussian centre
  double zoneK = 0, sigma = 0, amplitude = 1;
  double reference = 0;  // ∫ f over [0, 1)²
};

Integrand makeIntegrand(IntegrandFamily family, std::uint32_t seed, std::uint32_t instance,
                        const IntegrandParams& params = {});

// f at the fixed-point point (ux, uy)·2⁻³², in fp64 from the definitions (the CPU twin of evaluate.comp).
// Triangles locate the point exactly on the 2⁻³⁰ grid with the rule of evaluate.comp; `covered` counts the
// triangles that contain it.
double evaluateIntegrand(const Integrand& f, std::uint32_t ux, std::uint32_t uy, int* covered = nullptr);

// f at a real point of the square (quadrature): triangles use the point's 2⁻³⁰ fixed-point cell.
double evaluateAt(const Integrand& f, double x, double y);

// The instance in the layout of shaders/integrate/integrate_shared.h (doubles).
std::vector<double> packIntegrand(const Integrand& f);

// Counter-clockwise Delaunay triangulation (Bowyer–Watson) of the unit square's corners and `inner` points,
// all in 2⁻³⁰ fixed point. Throws Error(Exit::internal) if the result does not tile the square.
std::vector<Triangle> triangulateSquare(const std::vector<std::pair<std::int64_t, std::int64_t>>& inner);

}  // namespace stochspec
