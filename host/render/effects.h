// Effects drive the sampling: which effects a scene calls for, and the sampling domain each one that is on gets.
// An effect that is off takes no dimensions and its code is compiled out of the render shader.
#pragma once

#include <array>
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "render/scene.h"
#include "samplers/cpu_samplers.h"
#include "samplers/sampler_key.h"

namespace stochspec {

enum class Effect { antialiasing, defocus, softShadows, motionBlur };
inline constexpr int kEffects = 4;
const char* effectName(Effect e);  // "antialiasing", "defocus", "soft-shadows", "motion-blur"
// Throws Error(Exit::usage) for an unknown name.
Effect parseEffect(const std::string& name);

struct EffectState {
  bool on = false;
  std::string reason;
};

struct Effects {
  std::array<EffectState, kEffects> state;
  bool on(Effect e) const { return state[int(e)].on; }
};

// What the scene calls for; `forced` overrides an effect either way (for tests and for measuring what an effect
// costs), and the reason then says so.
Effects deriveEffects(const Scene& scene, const std::map<Effect, bool>& forced = {});

// One sampling domain. A pixel's estimates share one realization of the pixel, lens and time domains
// (n = estimates per pixel); every estimate has its own realization of the light domain (n = visibility rays).
struct Domain {
  std::uint32_t id = 0;  // gpu::kDomain*
  std::string name;      // pixel, lens, light, time
  int dims = 2;
  int first = 0;  // first global dimension: low-discrepancy strategies use dimensions first … first + dims − 1
  SamplerSpec spec;
  int n = 0;
  std::uint32_t seed = 0;
  std::uint32_t points = 0;  // gpu::kPoints*
  GridScales grid;           // kPointsStratified
  bool shuffle = false;      // independent domains take their points in a per-realization random order
  int poolSets = 0;          // kPointsPool: host-made realizations, n points each (uvec2)
  std::vector<std::uint32_t> pool;
};

inline constexpr int kPoolSets = 256;

// The domains of the effects that are on, packed in the order pixel, lens, light, time. `strategies` maps a
// domain name to its sampler key; `fallback` drives the others. Throws Error(Exit::usage) when a strategy
// cannot make the points a domain needs (e.g. a grid-based strategy with a non-square count).
std::vector<Domain> packDomains(const Effects& effects, const Scene& scene, int spp, const std::string& fallback,
                                const std::map<std::string, std::string>& strategies, std::uint32_t seed);

// `effect <name> on|off <reason>` per effect, then `domain <name> dims <first>-<last> strategy <key>` per domain.
std::string explain(const Effects& effects, const std::vector<Domain>& domains);

// Everything a render needs besides the device: the scene, what it simulates and how it samples.
struct RenderSetup {
  Scene scene;
  Effects effects;
  std::vector<Domain> domains;
  int spp = 1;  // estimates per pixel
  // The domain with gpu id `id`, or nullptr when its effect is off.
  const Domain* domain(std::uint32_t id) const {
    for (const Domain& d : domains)
      if (d.id == id) return &d;
    return nullptr;
  }
};

// Point e (in estimate order) of realization `realization` of a domain, as fixed point (render.comp's
// domainPoint). 1D domains use the x coordinate.
std::array<std::uint32_t, 2> domainPoint(const Domain& d, std::uint32_t realization, std::uint32_t e);

}  // namespace stochspec
