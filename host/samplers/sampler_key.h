// Sampler keys: family[.modifiers][:params], e.g. `random`, `jitter`, `gjitter:0.1`, `gjitter.unit.clamp:0.01`,
// `ugjitter:1,0.25`, `sobol.owen`, `sobol.lms`, `poisson:0.7`, `poisson.maximal`. Numbers are written back in their
// shortest round-trip form (canonicalKey). docs/hypotheses.md lists the variants that test readings of the paper.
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
  sobol,        // unscrambled: realization r is points [r·N, (r + 1)·N) of the sequence
  sobolSkip,    // unscrambled, from a random start index per realization
  sobolShift,   // random digital shift (XOR with one random word per dimension)
  sobolLinear,  // random linear matrix scrambling (Matoušek) and a digital shift
  sobolOwen,    // nested uniform (Owen) scrambling
  halton,
  hammersley,
  lhs,
  poisson,
  poissonMaximal  // maximal Poisson disk, conditioned on N points
};

inline constexpr double kDefaultPoissonRadius = 0.75;

// What σ of gjitter and bjitter is a fraction of: the grid spacing 1/√N (the suite's reading of the paper), 1/N,
// or the unit square. Key modifiers: none, `.n`, `.unit`.
enum class SigmaUnit { spacing, perN, unit };

struct SamplerSpec {
  Family family = Family::random;
  double sigma = 0;  // gjitter, bjitter, ugjitter: σ as a fraction of `sigmaUnit`
  SigmaUnit sigmaUnit = SigmaUnit::spacing;
  // `.radial`: σ is a 2D length, not per axis. gjitter: the RMS length of the offset (σ/√2 per axis); bjitter: the
  // radius of the disc the offset is uniform in.
  bool radial = false;
  bool clamp = false;        // gjitter, bjitter `.clamp`: points clamped into the square instead of wrapped (torus)
  double beta = 0;           // ugjitter: the fraction of one uniform grid shift applied per realization
  double poissonRadius = 0;  // poisson: minimum distance as a fraction of the densest (hexagonal) packing's
  std::string key;           // canonical key, as written to outputs

  bool gridBased() const {
    return family == Family::grid || family == Family::ujitter || family == Family::jitter ||
           family == Family::gjitter || family == Family::bjitter || family == Family::ugjitter ||
           family == Family::rotgrid;
  }
  bool sequence() const {
    return sobolFamily() || family == Family::halton || family == Family::hammersley || family == Family::lhs;
  }
  bool sobolFamily() const {
    return family == Family::sobol || family == Family::sobolSkip || family == Family::sobolShift ||
           family == Family::sobolLinear || family == Family::sobolOwen;
  }
  bool onGpu() const { return family != Family::poisson && family != Family::poissonMaximal; }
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
