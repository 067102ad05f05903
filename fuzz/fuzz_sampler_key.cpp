// Sampler keys (host/samplers/sampler_key.cpp). A key that parses must come back from its canonical form
// unchanged (outputs name runs by it), and point-count validation must not misbehave on it.
#include <cstdio>
#include <cstdlib>

#include "fuzz_input.h"
#include "samplers/sampler_key.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string key(reinterpret_cast<const char*>(data), size);
  return stochspec::fuzz::rejectOnlyWithError([&] {
    const stochspec::SamplerSpec spec = stochspec::parseSamplerKey(key);
    const stochspec::SamplerSpec again = stochspec::parseSamplerKey(spec.key);
    if (again.key != spec.key || stochspec::canonicalKey(spec) != spec.key) {
      std::fprintf(stderr, "canonical key of '%s' is not stable: '%s' -> '%s'\n", key.c_str(), spec.key.c_str(),
                   again.key.c_str());
      std::abort();
    }
    for (long long n : {0LL, 1LL, 255LL, 256LL, 1LL << 40})
      stochspec::fuzz::rejectOnlyWithError([&] { stochspec::validatePointCount(spec, n); });
  });
}
