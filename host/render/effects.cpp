#include "render/effects.h"

#include <algorithm>
#include <cmath>
#include <glm/geometric.hpp>
#include <iomanip>
#include <sstream>

#include "../../shaders/render/render_shared.h"  // beside its shader: the renderer's buffer layouts
#include "common/error.h"
#include "common/rng.h"

namespace stochspec {
namespace {

constexpr const char* kDomainNames[gpu::kDomains] = {"pixel", "lens", "light", "time"};

std::string number(double x) {
  std::ostringstream s;
  s << std::setprecision(6) << x;
  return s.str();
}

EffectState antialiasing(const Scene& s) {
  if (s.camera.antialias) return {true, "estimates spread over each pixel's footprint"};
  return {false, "camera.antialias = false: every ray passes through its pixel's centre"};
}

EffectState defocus(const Scene& s) {
  if (s.camera.apertureRadius > 0)
    return {true, "aperture radius " + number(s.camera.apertureRadius) + " > 0, focus distance " +
                      number(s.camera.focusDistance)};
  return {false, "aperture radius 0: pinhole camera"};
}

EffectState softShadows(const Scene& s) {
  for (const Light& l : s.lights)
    if (l.area())
      return {true, std::string(l.kind == LightKind::disc ? "disc" : "quad") + " light (line " +
                        std::to_string(l.line) + ") has area: " + std::to_string(s.lightSamples) +
                        " visibility rays per estimate"};
  return {false, s.lights.empty() ? "no lights" : "point lights only"};
}

EffectState motionBlur(const Scene& s) {
  const double shutter = s.camera.shutterClose - s.camera.shutterOpen;
  for (const Shape& shape : s.shapes)
    if (glm::length(shape.velocity) > 0) {
      if (shutter <= 0) return {false, "shutter interval is zero ('" + shape.name + "' has a velocity)"};
      return {true, "'" + shape.name + "' moves " + number(glm::length(shape.velocity) * shutter) +
                        " during the shutter [" + number(s.camera.shutterOpen) + ", " + number(s.camera.shutterClose) +
                        "]"};
    }
  return {false, "nothing moves"};
}

// A 1D Poisson-disk (hard-rod) set: n points on the unit circle at least r/n apart, uniform among all such
// configurations: gaps r/n + (1 − r)·(normalized exponential spacings), rotated by a uniform offset.
void poissonLine(int n, double r, std::uint32_t seed, std::uint32_t realization, std::uint32_t* out) {
  std::vector<double> gaps(static_cast<std::size_t>(n));
  double total = 0;
  for (int j = 0; j < n; ++j)
    total += gaps[std::size_t(j)] = -std::log(openUnit(randomWords(seed, realization, std::uint32_t(j), 0)[0]));
  double x = openUnit(randomWords(seed, realization, gpu::kRealizationDraw, 0)[0]);
  for (int j = 0; j < n; ++j) {
    out[2 * j] = std::uint32_t(std::llrint(std::fmod(x, 1.0) * 0x1p32) & 0xffffffffll);
    out[2 * j + 1] = 0;
    x += r / n + (1 - r) * gaps[std::size_t(j)] / total;
  }
}

Domain makeDomain(std::uint32_t id, int dims, int first, const std::string& key, int n, std::uint32_t seed) {
  Domain d;
  d.id = id;
  d.name = kDomainNames[id];
  d.dims = dims;
  d.first = first;
  d.spec = parseSamplerKey(key);
  d.n = n;
  const std::string what = "domain '" + d.name + "' (strategy " + d.spec.key + ")";
  if (dims == 1) {
    if (d.spec.family == Family::poissonMaximal || d.spec.radial)
      throw Error(Exit::usage,
                  what + " has no 1D form (" +
                      (d.spec.radial ? "`.radial` reads σ in 2D" : "the maximal sampler fills the square") + ")");
    // A rotation does nothing in 1D: rotgrid's 1D form is the shifted grid.
    if (d.spec.family == Family::rotgrid) d.spec.family = Family::ujitter;
  } else if (d.spec.gridBased() && gridSide(n) == 0) {
    throw Error(Exit::usage, what + " needs a square number of points per set, not " + std::to_string(n));
  }
  if (d.spec.sequence() && first + dims > kSequenceDims)
    throw Error(Exit::usage, what + " would need dimension " + std::to_string(first + dims - 1) + " (at most " +
                                 std::to_string(kSequenceDims - 1) + ")");
  // Low-discrepancy strategies share one seed: their domains are successive dimensions of one sequence, each
  // scrambled independently. The others draw independent sets per domain.
  d.seed = d.spec.sequence() ? seed : randomWords(seed, id, 0, 10)[0];
  d.shuffle = !d.spec.sequence();
  switch (familyKind(d.spec.family)) {
    case FamilyKind::random:
      d.points = gpu::kPointsRandom;
      break;
    case FamilyKind::sequence:
      d.points = gpu::kPointsSequence;
      break;
    case FamilyKind::grid: {
      d.points = gpu::kPointsStratified;
      // The sampler's own scales (σ's reading: `.n`, `.unit`, `.radial`) in 2D; a 1D domain's spacing is 1/n.
      const double unit = d.spec.sigmaUnit == SigmaUnit::unit ? 1.0 : double(n);
      d.grid = dims == 1 ? GridScales{std::uint32_t(n), d.spec.sigma / unit, d.spec.beta / n}
                         : gridScales(SamplerRun{d.spec, n, d.seed});
      break;
    }
    case FamilyKind::host:  // a pool of sets made on the host to pick from; 1D: poisson's line (checked above)
      d.points = gpu::kPointsPool;
      d.poolSets = kPoolSets;
      d.pool.resize(2 * std::size_t(n) * kPoolSets);
      if (dims == 1) {
        for (int r = 0; r < kPoolSets; ++r)
          poissonLine(n, d.spec.poissonRadius, d.seed, std::uint32_t(r), d.pool.data() + 2 * std::size_t(r) * n);
      } else {
        SamplerRun run{d.spec, n, d.seed};
        d.pool = generatePoints(run, 0, kPoolSets).xy;
      }
      break;
  }
  return d;
}

}  // namespace

const char* effectName(Effect e) {
  static constexpr const char* kNames[kEffects] = {"antialiasing", "defocus", "soft-shadows", "motion-blur"};
  return kNames[int(e)];
}

Effect parseEffect(const std::string& name) {
  for (int i = 0; i < kEffects; ++i)
    if (name == effectName(Effect(i))) return Effect(i);
  throw Error(Exit::usage, "unknown effect '" + name + "' (antialiasing, defocus, soft-shadows, motion-blur)");
}

Effects deriveEffects(const Scene& scene, const std::map<Effect, bool>& forced) {
  Effects e;
  e.state = {antialiasing(scene), defocus(scene), softShadows(scene), motionBlur(scene)};
  for (const auto& [effect, on] : forced) {
    EffectState& s = e.state[int(effect)];
    if (s.on != on) s = {on, std::string("forced ") + (on ? "on" : "off") + " (scene: " + s.reason + ")"};
  }
  return e;
}

std::vector<Domain> packDomains(const Effects& effects, const Scene& scene, int spp, const std::string& fallback,
                                const std::map<std::string, std::string>& strategies, std::uint32_t seed) {
  for (const auto& [name, key] : strategies)
    if (std::find(std::begin(kDomainNames), std::end(kDomainNames), name) == std::end(kDomainNames))
      throw Error(Exit::usage, "unknown domain '" + name + "' (pixel, lens, light, time)");
  auto keyOf = [&](const char* name) {
    auto it = strategies.find(name);
    return it == strategies.end() ? fallback : it->second;
  };
  struct Need {
    Effect effect;
    std::uint32_t id;
    int dims, n;
  };
  const Need needs[] = {{Effect::antialiasing, gpu::kDomainPixel, 2, spp},
                        {Effect::defocus, gpu::kDomainLens, 2, spp},
                        {Effect::softShadows, gpu::kDomainLight, 2, scene.lightSamples},
                        {Effect::motionBlur, gpu::kDomainTime, 1, spp}};
  std::vector<Domain> domains;
  int first = 0;
  for (const Need& need : needs) {
    if (!effects.on(need.effect)) continue;
    domains.push_back(makeDomain(need.id, need.dims, first, keyOf(kDomainNames[need.id]), need.n, seed));
    first += need.dims;
  }
  return domains;
}

std::string explain(const Effects& effects, const std::vector<Domain>& domains) {
  std::ostringstream s;
  for (int i = 0; i < kEffects; ++i)
    s << "effect " << effectName(Effect(i)) << ' ' << (effects.state[i].on ? "on" : "off") << ' '
      << effects.state[i].reason << '\n';
  for (const Domain& d : domains)
    s << "domain " << d.name << " dims " << d.first << '-' << d.first + d.dims - 1 << " strategy " << d.spec.key
      << '\n';
  return s.str();
}

std::array<std::uint32_t, 2> domainPoint(const Domain& d, std::uint32_t realization, std::uint32_t e) {
  const auto n = std::uint32_t(d.n);
  const std::uint32_t j =
      d.shuffle ? permuteIndex(e, n, randomWords(d.seed, realization, gpu::kRealizationDraw, 8)[0]) : e;
  switch (d.points) {
    case gpu::kPointsRandom: {
      const auto w = randomWords(d.seed, realization, j, 0);
      return {w[0], w[1]};
    }
    case gpu::kPointsStratified:
      return stratifiedPoint(d.spec, d.seed, d.grid, realization, j);
    case gpu::kPointsSequence:
      return {sequenceCoord(d.spec, d.seed, n, realization, j, std::uint32_t(d.first)),
              sequenceCoord(d.spec, d.seed, n, realization, j, std::uint32_t(d.first + 1))};
    default: {
      const std::uint32_t set =
          randomWords(d.seed, realization, gpu::kRealizationDraw, 9)[0] % std::uint32_t(d.poolSets);
      const std::size_t i = 2 * (std::size_t(set) * n + j);
      return {d.pool[i], d.pool[i + 1]};
    }
  }
}

}  // namespace stochspec
