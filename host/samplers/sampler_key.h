// Sampler keys: family[.modifiers][:params], e.g. `random`, `jitter`, `gjitter:0.1`, `gjitter.unit.clamp:0.01`,
// `ugjitter:1,0.25`, `sobol.owen`, `sobol.lms`, `poisson:0.7`, `poisson.maximal`. Numbers are written back in their
// shortest round-trip form (canonicalKey). docs/hypotheses.md lists the variants that test readings of the paper.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <iterator>
#include <string>
#include <vector>

#include "shared.h"

namespace stochspec {

// The strategies of shaders/common/shared.h's SS_FAMILIES, numbered as the shaders number them. Switches over a
// Family have no `default:`, so a new strategy fails to compile (-Wswitch is an error) wherever it needs a case.
enum class Family : std::uint32_t {
#define SS_FAMILY_ENUMERATOR(name, glslName, number, kind) name = number,
  SS_FAMILIES(SS_FAMILY_ENUMERATOR)
#undef SS_FAMILY_ENUMERATOR
};

// Where a family's points are made: random.comp, the grid shader (stratified_point.glsl), the sequence shader
// (sequence_point.glsl) or the host.
enum class FamilyKind { random, grid, sequence, host };

inline constexpr FamilyKind kFamilyKinds[] = {
#define SS_FAMILY_KIND(name, glslName, number, kind) FamilyKind::kind,
    SS_FAMILIES(SS_FAMILY_KIND)
#undef SS_FAMILY_KIND
};
inline constexpr std::size_t kFamilyCount = std::size(kFamilyKinds);

// The list's numbers are 0, 1, … in order: tables indexed by a Family (the kinds, the key names) line up.
constexpr bool familiesNumberedInOrder() {
  std::uint32_t next = 0;
#define SS_FAMILY_IN_ORDER(name, glslName, number, kind) \
  if (number != next++) return false;
  SS_FAMILIES(SS_FAMILY_IN_ORDER)
#undef SS_FAMILY_IN_ORDER
  return true;
}
static_assert(familiesNumberedInOrder(), "SS_FAMILIES must number its entries 0, 1, … in order");

constexpr FamilyKind familyKind(Family f) { return kFamilyKinds[std::size_t(f)]; }

// Every family, in the list's order (for tests and tables that must cover them all).
constexpr std::array<Family, kFamilyCount> allFamilies() {
  std::array<Family, kFamilyCount> all{};
  for (std::size_t i = 0; i < kFamilyCount; ++i) all[i] = Family(i);
  return all;
}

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

  bool gridBased() const { return familyKind(family) == FamilyKind::grid; }
  bool sequence() const { return familyKind(family) == FamilyKind::sequence; }
  bool onGpu() const { return familyKind(family) != FamilyKind::host; }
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
