// Effects drive the sampling (host/render/effects.cpp): which effects a scene turns on, how domains are packed,
// and the sample points of each domain: stratified where the strategy promises it, in every dimension used.
#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <regex>
#include <set>
#include <sstream>
#include <tuple>

#include "../shaders/render/render_shared.h"
#include "common/error.h"
#include "render/effects.h"

namespace stochspec {
namespace {

// Every effect on: a lens, an area light, something moving during a shutter.
Scene fullScene() {
  Scene s;
  s.camera.width = s.camera.height = 8;
  s.camera.apertureRadius = 0.1;
  s.camera.shutterClose = 1;
  Shape ball;
  ball.name = "ball";
  ball.radius = 1;
  ball.velocity = {1, 0, 0};
  s.shapes = {ball};
  Light disc;
  disc.kind = LightKind::disc, disc.radius = 1, disc.line = 12;
  s.lights = {disc};
  s.lightSamples = 16;
  return s;
}

int totalDims(const std::vector<Domain>& domains) {
  int n = 0;
  for (const Domain& d : domains) n += d.dims;
  return n;
}

TEST(Effects, DerivedFromTheScene) {
  Scene s = fullScene();
  Effects e = deriveEffects(s);
  for (int i = 0; i < kEffects; ++i) EXPECT_TRUE(e.state[i].on) << effectName(Effect(i));
  s.camera.apertureRadius = 0;
  s.lights[0].kind = LightKind::point;
  s.shapes[0].velocity = {0, 0, 0};
  e = deriveEffects(s);
  EXPECT_TRUE(e.on(Effect::antialiasing));
  EXPECT_FALSE(e.on(Effect::defocus));
  EXPECT_FALSE(e.on(Effect::softShadows));
  EXPECT_FALSE(e.on(Effect::motionBlur));
  s.shapes[0].velocity = {0, 1, 0};
  s.camera.shutterClose = 0;  // moving, but the shutter is closed at once
  EXPECT_FALSE(deriveEffects(s).on(Effect::motionBlur));
  s.camera.antialias = false;
  EXPECT_FALSE(deriveEffects(s).on(Effect::antialiasing));
}

TEST(Effects, ExplainPrintsOneLinePerEffectAndDomain) {
  const Scene s = fullScene();
  const Effects e = deriveEffects(s);
  const std::string text = explain(e, packDomains(e, s, 16, "sobol.owen", {}, 1));
  const std::regex effect("effect (antialiasing|defocus|soft-shadows|motion-blur) (on|off) .+");
  const std::regex domain("domain (pixel|lens|light|time) dims [0-9]+-[0-9]+ strategy [^ ]+");
  std::istringstream lines(text);
  std::vector<std::string> effects, domains;
  for (std::string line; std::getline(lines, line);) {
    if (std::regex_match(line, effect))
      effects.push_back(line);
    else if (std::regex_match(line, domain))
      domains.push_back(line);
    else
      ADD_FAILURE() << "unexpected line: " << line;
  }
  EXPECT_EQ(effects.size(), 4u);
  ASSERT_EQ(domains.size(), 4u);
  EXPECT_EQ(domains[0], "domain pixel dims 0-1 strategy sobol.owen");
  EXPECT_EQ(domains[1], "domain lens dims 2-3 strategy sobol.owen");
  EXPECT_EQ(domains[2], "domain light dims 4-5 strategy sobol.owen");
  EXPECT_EQ(domains[3], "domain time dims 6-6 strategy sobol.owen");
}

// Turning one effect on adds exactly its domain, with its dimensions, and moves no other domain's strategy.
TEST(Effects, EachEffectAddsExactlyItsDomain) {
  const Scene s = fullScene();
  const std::vector<Domain> all = packDomains(deriveEffects(s), s, 16, "jitter", {}, 1);
  for (int i = 0; i < kEffects; ++i) {
    SCOPED_TRACE(effectName(Effect(i)));
    const std::vector<Domain> without = packDomains(deriveEffects(s, {{Effect(i), false}}), s, 16, "jitter", {}, 1);
    ASSERT_EQ(without.size() + 1, all.size());
    const auto missing = std::find_if(all.begin(), all.end(), [&](const Domain& d) {
      return std::none_of(without.begin(), without.end(), [&](const Domain& w) { return w.id == d.id; });
    });
    ASSERT_NE(missing, all.end());
    EXPECT_EQ(missing->id, std::uint32_t(i));  // effect i owns domain i (pixel, lens, light, time)
    EXPECT_EQ(totalDims(all) - totalDims(without), missing->dims);
    for (const Domain& w : without)
      for (const Domain& a : all) {
        if (a.id == w.id) {
          EXPECT_EQ(a.seed, w.seed) << "domain " << a.name << " changed its points";
        }
      }
  }
}

TEST(Effects, StrategiesThatCannotMakeADomainAreUsageErrors) {
  const Scene s = fullScene();
  const Effects e = deriveEffects(s);
  EXPECT_THROW(packDomains(e, s, 8, "jitter", {}, 1), Error);  // 8 estimates: not k²
  EXPECT_NO_THROW(packDomains(e, s, 8, "jitter", {{"pixel", "random"}, {"lens", "sobol.owen"}}, 1));
  EXPECT_THROW(packDomains(e, s, 16, "jitter", {{"shutter", "random"}}, 1), Error);  // no such domain
  EXPECT_THROW(parseEffect("bloom"), Error);
}

// σ is read as the key says in every domain: a fraction of the spacing (1/√n in 2D, 1/n in 1D), of 1/n (`.n`) or
// of the unit square (`.unit`), as the spectrum's sampler reads it (gridScales).
TEST(Effects, JitterScalesFollowTheKeysReadingOfSigma) {
  const Scene s = fullScene();
  const Effects e = deriveEffects(s);
  for (const auto& [key, twoD, oneD] : {std::tuple{"gjitter:0.2", 0.2 / 4, 0.2 / 16},
                                        {"gjitter.n:0.2", 0.2 / 16, 0.2 / 16},
                                        {"gjitter.unit:0.2", 0.2, 0.2},
                                        {"bjitter.n:0.2", 0.2 / 16, 0.2 / 16}})
    for (const Domain& d : packDomains(e, s, 16, key, {}, 1)) {
      SCOPED_TRACE(std::string(key) + " " + d.name);
      EXPECT_DOUBLE_EQ(d.grid.jitter, d.dims == 1 ? oneD : twoD);
      if (d.dims == 2) {
        EXPECT_EQ(d.grid.jitter, gridScales(SamplerRun{d.spec, 16, d.seed}).jitter);
      }
    }
  EXPECT_THROW(packDomains(e, s, 16, "gjitter.radial:0.2", {}, 1), Error);  // the time domain is 1D
}

// The n points of one realization of domain d, as unit coordinates.
std::vector<std::array<double, 2>> pointsOf(const Domain& d, std::uint32_t realization) {
  std::vector<std::array<double, 2>> out;
  for (int e = 0; e < d.n; ++e) {
    const auto u = domainPoint(d, realization, std::uint32_t(e));
    out.push_back({u[0] * 0x1p-32, u[1] * 0x1p-32});
  }
  return out;
}

// n = 2^m points of one coordinate fall one per interval [i/n, (i+1)/n).
bool stratified1D(const std::vector<std::array<double, 2>>& p, int c) {
  std::set<int> cells;
  for (const auto& q : p) cells.insert(int(q[std::size_t(c)] * double(p.size())));
  return cells.size() == p.size();
}

// Every dimension a low-discrepancy strategy spends on a domain keeps its one-dimensional stratification, and
// jittered domains (2D grids, 1D time) stay stratified after the per-realization shuffle.
TEST(Effects, DomainPointsKeepTheirStratification) {
  const Scene s = fullScene();
  const Effects e = deriveEffects(s);
  for (const char* key : {"sobol.owen", "halton", "lhs"}) {
    SCOPED_TRACE(key);
    for (const Domain& d : packDomains(e, s, 16, key, {}, 3))
      for (std::uint32_t r = 0; r < 4; ++r)
        for (int c = 0; c < d.dims; ++c) {
          if (std::string(key) == "halton" && d.first + c > 0) continue;  // bases 3, 5, … stratify by powers of b
          EXPECT_TRUE(stratified1D(pointsOf(d, r), c)) << d.name << " coordinate " << c;
        }
  }
  for (const Domain& d : packDomains(e, s, 16, "jitter", {}, 3)) {
    SCOPED_TRACE(d.name);
    const auto p = pointsOf(d, 5);
    if (d.dims == 1) {
      EXPECT_TRUE(stratified1D(p, 0));
    } else {
      std::set<int> cells;
      for (const auto& q : p) cells.insert(int(q[0] * 4) + 4 * int(q[1] * 4));
      EXPECT_EQ(cells.size(), 16u);
    }
  }
}

// Sobol dimensions 2–7 (Joe–Kuo direction numbers): every pair of successive dimensions is a (t, 2)-net with
// t ≤ 1: the first 2^m points put at most 2 in each elementary box of area 2^(−m) (random points would put
// up to ~5).
TEST(Effects, SobolDimensionsPairIntoNets) {
  Scene s = fullScene();
  const Effects e = deriveEffects(s);
  for (const Domain& d : packDomains(e, s, 64, "sobol.owen", {}, 9)) {
    if (d.dims != 2) continue;
    SCOPED_TRACE(d.name);
    const auto p = pointsOf(d, 2);
    for (int a = 0; a <= 6; ++a) {
      std::map<std::pair<int, int>, int> boxes;
      for (const auto& q : p) ++boxes[{int(q[0] * (1 << a)), int(q[1] * (1 << (6 - a)))}];
      for (const auto& [box, count] : boxes) EXPECT_LE(count, 2) << "box " << a;
    }
  }
}

TEST(Effects, PoissonDomainsComeFromAHostPool) {
  const Scene s = fullScene();
  const Effects e = deriveEffects(s);
  for (const Domain& d : packDomains(e, s, 16, "poisson", {}, 3)) {
    SCOPED_TRACE(d.name);
    EXPECT_EQ(d.points, gpu::kPointsPool);
    EXPECT_EQ(d.pool.size(), 2 * std::size_t(d.n) * kPoolSets);
    if (d.dims != 1) continue;
    // The 1D form keeps every pair at least r/n apart on the circle.
    auto p = pointsOf(d, 1);
    std::sort(p.begin(), p.end());
    for (std::size_t i = 0; i < p.size(); ++i) {
      double gap = (i + 1 < p.size() ? p[i + 1][0] : p[0][0] + 1) - p[i][0];
      EXPECT_GE(gap, d.spec.poissonRadius / d.n - 1e-9);
    }
  }
}

}  // namespace
}  // namespace stochspec
