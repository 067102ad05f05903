#include "samplers/sampler_key.h"

#include <algorithm>
#include <charconv>
#include <cmath>

#include "common/error.h"
#include "common/limits.h"

namespace stochspec {
namespace {

double parseNumber(const std::string& key, const std::string& text) {
  double value = 0;
  const char* end = text.data() + text.size();
  auto [ptr, ec] = std::from_chars(text.data(), end, value);
  if (ec != std::errc() || ptr != end || !std::isfinite(value))
    throw Error(Exit::usage, "sampler '" + key + "': parameter '" + text + "' is not a number");
  return value;
}

// The shortest text that parses back to the same double: "gjitter:0.10" and "gjitter:.1" name one sampler.
std::string shortest(double value) {
  char text[32];
  auto [end, ec] = std::to_chars(text, text + sizeof text, value);
  return std::string(text, end);
}

}  // namespace

namespace {

// Families by name, one entry per family in the list's order (checked below); `params` is how many numbers
// follow the colon (poisson's one is optional).
struct FamilyName {
  const char* name;
  Family family;
  int params;
  const char* usage;
};
constexpr FamilyName kFamilies[] = {
    {"random", Family::random, 0, "random"},
    {"grid", Family::grid, 0, "grid"},
    {"ujitter", Family::ujitter, 0, "ujitter"},
    {"jitter", Family::jitter, 0, "jitter"},
    {"gjitter", Family::gjitter, 1, "gjitter[.n|.unit][.radial][.clamp]:σ"},
    {"bjitter", Family::bjitter, 1, "bjitter[.n|.unit][.radial|.clamp]:σ"},
    {"ugjitter", Family::ugjitter, 2, "ugjitter:β,σ"},
    {"rotgrid", Family::rotgrid, 0, "rotgrid"},
    {"sobol", Family::sobol, 0, "sobol"},
    {"sobol.skip", Family::sobolSkip, 0, "sobol.skip"},
    {"sobol.shift", Family::sobolShift, 0, "sobol.shift"},
    {"sobol.lms", Family::sobolLinear, 0, "sobol.lms"},
    {"sobol.owen", Family::sobolOwen, 0, "sobol.owen"},
    {"halton", Family::halton, 0, "halton"},
    {"hammersley", Family::hammersley, 0, "hammersley"},
    {"lhs", Family::lhs, 0, "lhs"},
    {"poisson", Family::poisson, 1, "poisson[:ρ]"},
    {"poisson.maximal", Family::poissonMaximal, 0, "poisson.maximal"},
};
constexpr bool everyFamilyNamedInOrder() {
  if (std::size(kFamilies) != kFamilyCount) return false;
  for (std::size_t i = 0; i < kFamilyCount; ++i)
    if (kFamilies[i].family != Family(i)) return false;
  return true;
}
static_assert(everyFamilyNamedInOrder(), "kFamilies needs one entry per SS_FAMILIES entry, in its order");

// Spellings that name the same sampler (the randomization is always Owen scrambling).
std::string unalias(const std::string& family) {
  if (family == "halton.owen") return "halton";
  if (family == "hammersley.owen") return "hammersley";
  return family;
}

// The modifiers of gjitter and bjitter in their canonical order.
std::string jitterModifiers(const SamplerSpec& spec) {
  std::string m = spec.sigmaUnit == SigmaUnit::perN ? ".n" : spec.sigmaUnit == SigmaUnit::unit ? ".unit" : "";
  if (spec.radial) m += ".radial";
  if (spec.clamp) m += ".clamp";
  return m;
}

// Splits `gjitter.unit.clamp` into the family name and sets the modifiers on `spec`; other names are returned
// whole. Throws Error(Exit::usage) for a modifier the family does not have.
std::string takeJitterModifiers(const std::string& key, const std::string& name, SamplerSpec& spec) {
  const size_t dot = name.find('.');
  const std::string family = name.substr(0, dot);
  if (dot == std::string::npos || (family != "gjitter" && family != "bjitter")) return name;
  std::string usage;
  for (const FamilyName& f : kFamilies)
    if (family == f.name) usage = f.usage;
  for (size_t start = dot + 1; start <= name.size();) {
    const size_t next = std::min(name.find('.', start), name.size());
    const std::string m = name.substr(start, next - start);
    const bool unitSet = spec.sigmaUnit != SigmaUnit::spacing;
    if (m == "n" && !unitSet)
      spec.sigmaUnit = SigmaUnit::perN;
    else if (m == "unit" && !unitSet)
      spec.sigmaUnit = SigmaUnit::unit;
    else if (m == "radial" && !spec.radial)
      spec.radial = true;
    else if (m == "clamp" && !spec.clamp)
      spec.clamp = true;
    else
      throw Error(Exit::usage,
                  "sampler '" + key + "': unknown or repeated modifier '." + m + "' (expected " + usage + ")");
    start = next + 1;
  }
  // The disc of bjitter.radial does not split into axes, which the clamped border's theory needs.
  if (family == "bjitter" && spec.radial && spec.clamp)
    throw Error(Exit::usage,
                "sampler '" + key + "': bjitter takes .radial or .clamp, not both (expected " + usage + ")");
  return family;
}

}  // namespace

std::string canonicalKey(const SamplerSpec& spec) {
  const std::string name = kFamilies[std::size_t(spec.family)].name;
  switch (spec.family) {
    case Family::gjitter:
    case Family::bjitter:
      return name + jitterModifiers(spec) + ":" + shortest(spec.sigma);
    case Family::ugjitter:
      return name + ":" + shortest(spec.beta) + "," + shortest(spec.sigma);
    case Family::poisson:
      return spec.poissonRadius == kDefaultPoissonRadius ? name : name + ":" + shortest(spec.poissonRadius);
    case Family::random:
    case Family::grid:
    case Family::ujitter:
    case Family::jitter:
    case Family::rotgrid:
    case Family::sobol:
    case Family::sobolSkip:
    case Family::sobolShift:
    case Family::sobolLinear:
    case Family::sobolOwen:
    case Family::halton:
    case Family::hammersley:
    case Family::lhs:
    case Family::poissonMaximal:
      return name;  // no parameters
  }
  throw Error(Exit::internal, "canonicalKey: family number " + std::to_string(std::uint32_t(spec.family)));
}

std::vector<std::string> knownFamilies() {
  std::vector<std::string> names;
  for (const FamilyName& f : kFamilies) names.push_back(f.usage);
  return names;
}

SamplerSpec parseSamplerKey(const std::string& key) {
  const size_t colon = key.find(':');
  SamplerSpec spec;
  const std::string name = takeJitterModifiers(key, unalias(key.substr(0, colon)), spec);
  std::vector<double> values;
  if (colon != std::string::npos) {
    for (size_t start = colon + 1;;) {
      const size_t comma = key.find(',', start);
      values.push_back(parseNumber(key, key.substr(start, comma == std::string::npos ? comma : comma - start)));
      if (comma == std::string::npos) break;
      start = comma + 1;
    }
  }
  const FamilyName* found = nullptr;
  for (const FamilyName& f : kFamilies)
    if (name == f.name) found = &f;
  if (!found) {
    std::string known;
    for (const auto& f : knownFamilies()) known += (known.empty() ? "" : ", ") + f;
    throw Error(Exit::usage, "unknown sampler '" + key + "' (known: " + known + ")");
  }
  const bool optional = found->family == Family::poisson;
  if (int(values.size()) != found->params && !(optional && values.empty()))
    throw Error(Exit::usage, "sampler '" + key + "': expected " + found->usage);
  spec.family = found->family;
  if (found->params > 0 && found->family != Family::poisson) {
    const double sigma = values.back();
    if (!(sigma >= 0 && sigma <= kMaxSigma))
      throw Error(Exit::usage, "sampler '" + key + "': σ must be in [0, " + shortest(kMaxSigma) + "] grid spacings");
  }
  switch (spec.family) {
    case Family::gjitter:
    case Family::bjitter:
      spec.sigma = values[0];
      break;
    case Family::ugjitter:
      spec.beta = values[0], spec.sigma = values[1];
      if (spec.beta < 0 || spec.beta > 1) throw Error(Exit::usage, "sampler '" + key + "': β must be in [0, 1]");
      break;
    case Family::poisson:
      spec.poissonRadius = values.empty() ? kDefaultPoissonRadius : values[0];
      if (spec.poissonRadius <= 0 || spec.poissonRadius > 0.75)
        throw Error(Exit::usage, "sampler '" + key +
                                     "': relative radius must be in (0, 0.75] (dart throwing jams "
                                     "near 0.78)");
      break;
    case Family::random:
    case Family::grid:
    case Family::ujitter:
    case Family::jitter:
    case Family::rotgrid:
    case Family::sobol:
    case Family::sobolSkip:
    case Family::sobolShift:
    case Family::sobolLinear:
    case Family::sobolOwen:
    case Family::halton:
    case Family::hammersley:
    case Family::lhs:
    case Family::poissonMaximal:
      break;  // no parameters
  }
  spec.key = canonicalKey(spec);
  return spec;
}

int gridSide(long long n) {
  if (n <= 0) return 0;
  long long k = std::llround(std::sqrt(double(n)));
  return k * k == n ? int(k) : 0;
}

void validatePointCount(const SamplerSpec& spec, long long n) {
  checked(kPointsBound, n);
  if (spec.gridBased() && gridSide(n) == 0)
    throw Error(Exit::usage,
                "sampler '" + spec.key + "' needs a square number of points (k×k grid), got " + std::to_string(n));
}

}  // namespace stochspec
