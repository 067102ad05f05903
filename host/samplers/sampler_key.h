// Sampler keys: family[:params], e.g. `random`, `jitter`, `gjitter:0.1`, `ugjitter:1,0.25`, `sobol.owen`,
// `poisson:0.7`. Numbers are written back in their shortest round-trip form (canonicalKey).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace stochspec {

enum class Family {
  random,
  grid,
  ujitter,
  jitter,
  gjitter,
  bjitter,
  ugjitter,
  rotgrid,
  sobolOwen,
  halton,
  hammersley,
  lhs,
  poisson
};

inline constexpr double kDefaultPoissonRadius = 0.75;

struct SamplerSpec {
  Family family = Family::random;
  double sigma = 0;          // gjitter, bjitter, ugjitter: σ as a fraction of the grid spacing 1/√N
  double beta = 0;           // ugjitter: the fraction of one uniform grid shift applied per realization
  double poissonRadius = 0;  // poisson: minimum distance as a fraction of the densest (hexagonal) packing's
  std::string key;           // canonical key, as written to outputs

  bool gridBased() const {
    return family == Family::grid || family == Family::ujitter || family == Family::jitter ||
           family == Family::gjitter || family == Family::bjitter || family == Family::ugjitter ||
           family == Family::rotgrid;
  }
  bool sequence() const {
    return family == Family::sobolOwen || family == Family::halton || family == Family::hammersley ||
           family == Family::lhs;
  }
  bool onGpu() const { return family != Family::poisson; }
};

// Throws Error(Exit::usage) for an unknown family or bad parameter: σ in [0, kMaxSigma] (common/limits.h), β in
// [0, 1], ρ in (0, 0.75].
SamplerSpec parseSamplerKey(const std::string& key);

// The key written to outputs, rebuilt from the parsed values (numbers in their shortest round-trip form).
std::string canonicalKey(const SamplerSpec& spec);

// Throws Error(Exit::usage) unless n is in kPointsBound and, for grid-based strategies, n = k².
void validatePointCount(const SamplerSpec& spec, long long n);

// k for n = k², or 0 when n is not a perfect square.
int gridSide(long long n);

// Keys the CLI documents (for --help and error messages).
std::vector<std::string> knownFamilies();

// Everything that defines a set of realizations.
struct SamplerRun {
  SamplerSpec spec;
  int n = 0;
  std::uint32_t seed = 0;
};

}  // namespace stochspec
