#include "samplers/sampler_key.h"

#include <charconv>
#include <cmath>

#include "common/error.h"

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

std::string canonicalKey(const SamplerSpec& spec) {
  switch (spec.family) {
    case Family::random:
      return "random";
    case Family::grid:
      return "grid";
    case Family::ujitter:
      return "ujitter";
    case Family::jitter:
      return "jitter";
    case Family::gjitter:
      return "gjitter:" + shortest(spec.sigma);
    case Family::poisson:
      return spec.poissonRadius == kDefaultPoissonRadius ? "poisson" : "poisson:" + shortest(spec.poissonRadius);
  }
  return "";
}

std::vector<std::string> knownFamilies() {
  return {"random", "grid", "ujitter", "jitter", "gjitter:SIGMA", "poisson[:RHO]"};
}

SamplerSpec parseSamplerKey(const std::string& key) {
  size_t colon = key.find(':');
  std::string family = key.substr(0, colon);
  bool hasParam = colon != std::string::npos;
  std::string param = hasParam ? key.substr(colon + 1) : "";
  SamplerSpec spec;
  auto noParam = [&] {
    if (hasParam) throw Error(Exit::usage, "sampler '" + key + "' takes no parameter");
  };
  if (family == "random") {
    noParam();
    spec.family = Family::random;
  } else if (family == "grid") {
    noParam();
    spec.family = Family::grid;
  } else if (family == "ujitter") {
    noParam();
    spec.family = Family::ujitter;
  } else if (family == "jitter") {
    noParam();
    spec.family = Family::jitter;
  } else if (family == "gjitter") {
    if (!hasParam) throw Error(Exit::usage, "sampler 'gjitter' needs σ, e.g. gjitter:0.1");
    spec.family = Family::gjitter;
    spec.sigma = parseNumber(key, param);
    if (spec.sigma < 0) throw Error(Exit::usage, "sampler '" + key + "': σ must be ≥ 0");
  } else if (family == "poisson") {
    spec.family = Family::poisson;
    spec.poissonRadius = hasParam ? parseNumber(key, param) : kDefaultPoissonRadius;
    if (spec.poissonRadius <= 0 || spec.poissonRadius > 0.75)
      throw Error(Exit::usage, "sampler '" + key +
                                   "': relative radius must be in (0, 0.75] (dart throwing "
                                   "jams near 0.78)");
  } else {
    std::string known;
    for (const auto& f : knownFamilies()) known += (known.empty() ? "" : ", ") + f;
    throw Error(Exit::usage, "unknown sampler '" + key + "' (known: " + known + ")");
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
  if (n <= 0) throw Error(Exit::usage, "the number of points must be positive (got " + std::to_string(n) + ")");
  if (n > (1 << 24)) throw Error(Exit::usage, "at most 2^24 points per realization (got " + std::to_string(n) + ")");
  if (spec.gridBased() && gridSide(n) == 0)
    throw Error(Exit::usage,
                "sampler '" + spec.key + "' needs a square number of points (k×k grid), got " + std::to_string(n));
}

}  // namespace stochspec
