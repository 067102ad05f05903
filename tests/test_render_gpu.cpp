// The renderer on the device against its fp64 CPU twin, the effects-drive-sampling contract, and closed forms:
// irradiance under a disc light, the thin-lens circle of confusion, the smear of a moving shape; estimate ranges
// (what render shards compute) against the whole render and the twin.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <numbers>

#include "../shaders/render/render_shared.h"
#include "gpu_fixture.h"
#include "render/cpu_render.h"
#include "render/geometry.h"
#include "render/gpu_render.h"

namespace stochspec {
namespace {

Shape sphere(Vec3 c, double r, Vec3 albedo, Vec3 emission = {0, 0, 0}) {
  Shape s;
  s.kind = ShapeKind::sphere, s.center = c, s.radius = r, s.albedo = albedo, s.emission = emission;
  s.name = "sphere";
  return s;
}

Shape quad(Vec3 corner, Vec3 e1, Vec3 e2, Vec3 albedo) {
  Shape s;
  s.kind = ShapeKind::quad, s.center = corner, s.edge1 = e1, s.edge2 = e2, s.albedo = albedo;
  s.name = "quad";
  return s;
}

Light discLight(Vec3 c, double r, Vec3 radiance) {
  Light l;
  l.kind = LightKind::disc, l.position = c, l.radius = r, l.normal = {0, -1, 0}, l.intensity = radiance;
  return l;
}

Light pointLight(Vec3 p, Vec3 intensity) {
  Light l;
  l.kind = LightKind::point, l.position = p, l.intensity = intensity;
  return l;
}

// A floor, a ball, an occluding square and a small emitter; each test turns on what it needs.
Scene testScene(int size) {
  Scene s;
  s.file = "test", s.name = "test";
  s.camera.position = {0, 1.5, 4}, s.camera.target = {0, 0.3, 0};
  s.camera.fovY = 40, s.camera.width = size, s.camera.height = size;
  s.camera.focusDistance = 4;
  s.shapes = {quad({-3, 0, -3}, {0, 0, 6}, {6, 0, 0}, {0.7, 0.7, 0.7}), sphere({0.4, 0.5, 0}, 0.5, {0.8, 0.4, 0.3}),
              quad({-1, 1.2, -0.5}, {0, 0, 0.6}, {0.6, 0, 0}, {0.5, 0.5, 0.9}),
              sphere({-1, 1.6, -2}, 0.1, {0, 0, 0}, {6, 5, 4})};
  s.lights = {pointLight({2, 4, 3}, {20, 20, 20})};
  s.lightSamples = 4;
  return s;
}

RenderSetup setupOf(const Scene& scene, const std::string& key, int spp, const std::map<Effect, bool>& forced = {},
                    std::uint32_t seed = 7) {
  RenderSetup s;
  s.scene = scene;
  s.effects = deriveEffects(scene, forced);
  s.domains = packDomains(s.effects, scene, spp, key, {}, seed);
  s.spp = spp;
  return s;
}

// GPU (fp32) against the twin (fp64) at every pixel (compareWithTwin states the tolerance).
void expectMatchesTwin(const RenderSetup& setup, const Image& gpu) {
  const TwinComparison c = compareWithTwin(setup, gpu, 0);
  EXPECT_EQ(c.mismatches, 0) << "largest difference " << c.maxDiff;
  EXPECT_LE(16 * c.flips, c.pixels) << c.flips << " pixels with a flipped estimate";
}

class RenderGpu : public GpuTest {};

struct EffectCase {
  const char* name;
  bool defocus, area, motion;
};

class RenderEffects : public RenderGpu, public ::testing::WithParamInterface<std::tuple<EffectCase, const char*>> {};

TEST_P(RenderEffects, TinyImageMatchesTheCpuTwin) {
  const auto& [c, key] = GetParam();
  Scene scene = testScene(16);
  if (c.defocus) scene.camera.apertureRadius = 0.2, scene.camera.focusDistance = 3;
  if (c.area) scene.lights.push_back(discLight({0, 3, 0}, 0.8, {4, 4, 4}));
  if (c.motion) scene.camera.shutterClose = 1, scene.shapes[1].velocity = {0.6, 0, 0};
  const RenderSetup setup = setupOf(scene, key, 4);
  EXPECT_EQ(setup.effects.on(Effect::defocus), c.defocus);
  EXPECT_EQ(setup.effects.on(Effect::softShadows), c.area);
  EXPECT_EQ(setup.effects.on(Effect::motionBlur), c.motion);
  const Image gpu = renderOnGpu(*ctx_, setup).image;
  expectMatchesTwin(setup, gpu);
}

INSTANTIATE_TEST_SUITE_P(
    Effects, RenderEffects,
    ::testing::Combine(::testing::Values(EffectCase{"pixel", false, false, false},
                                         EffectCase{"defocus", true, false, false},
                                         EffectCase{"soft", false, true, false},
                                         EffectCase{"motion", false, false, true}, EffectCase{"all", true, true, true}),
                       ::testing::Values("jitter", "sobol.owen", "gjitter:0.5", "halton", "poisson", "rotgrid")),
    [](const auto& p) {
      std::string key = std::get<1>(p.param);
      for (char& ch : key)
        if (!std::isalnum(static_cast<unsigned char>(ch))) ch = '_';
      return std::string(std::get<0>(p.param).name) + "_" + key;
    });

bool bitwiseEqual(const Image& a, const Image& b) {
  return a.rgb.size() == b.rgb.size() && std::memcmp(a.rgb.data(), b.rgb.data(), a.rgb.size() * sizeof(float)) == 0;
}

TEST_F(RenderGpu, StaticSceneEqualsTheMotionPathWithZeroMotion) {
  Scene scene = testScene(16);
  scene.camera.apertureRadius = 0.1;
  scene.lights.push_back(discLight({0, 3, 0}, 0.8, {4, 4, 4}));
  scene.camera.shutterClose = 1;  // a shutter, but nothing moves
  for (const char* key : {"sobol.owen", "jitter", "random"}) {
    SCOPED_TRACE(key);
    const RenderSetup still = setupOf(scene, key, 4);
    EXPECT_EQ(still.domain(gpu::kDomainTime), nullptr);
    EXPECT_EQ(explain(still.effects, still.domains).find("domain time"), std::string::npos);
    const RenderSetup forced = setupOf(scene, key, 4, {{Effect::motionBlur, true}});
    ASSERT_NE(forced.domain(gpu::kDomainTime), nullptr);
    EXPECT_TRUE(bitwiseEqual(renderOnGpu(*ctx_, still).image, renderOnGpu(*ctx_, forced).image));
  }
}

TEST_F(RenderGpu, RerunsWithTheSameSeedAreBitwiseIdentical) {
  Scene scene = testScene(16);
  scene.lights.push_back(discLight({0, 3, 0}, 0.8, {4, 4, 4}));
  const RenderSetup setup = setupOf(scene, "gjitter:0.25", 4);
  EXPECT_TRUE(bitwiseEqual(renderOnGpu(*ctx_, setup).image, renderOnGpu(*ctx_, setup).image));
  EXPECT_FALSE(bitwiseEqual(renderOnGpu(*ctx_, setup).image,
                            renderOnGpu(*ctx_, setupOf(scene, "gjitter:0.25", 4, {}, 8)).image));
}

// A floor point straight below a disc light of radius R at height h: E = π·L·R²/(h² + R²), so a white diffuse
// floor leaves radiance L·R²/(h² + R²).
TEST_F(RenderGpu, IrradianceUnderAnUnoccludedDiscLightIsAnalytic) {
  Scene s;
  s.file = s.name = "disc";
  s.camera.position = {0, 1, 0}, s.camera.target = {0, 0, 0}, s.camera.up = {0, 0, -1};
  s.camera.fovY = 1, s.camera.width = s.camera.height = 1, s.camera.antialias = false;
  const double h = 2, r = 0.75, le = 3;
  s.shapes = {quad({-5, 0, -5}, {0, 0, 10}, {10, 0, 0}, {1, 1, 1})};
  s.lights = {discLight({0, h, 0}, r, {le, le, le})};
  s.lightSamples = 256;
  const double expected = le * r * r / (h * h + r * r);
  for (const char* key : {"sobol.owen", "jitter"}) {
    SCOPED_TRACE(key);
    const RenderSetup setup = setupOf(s, key, 16);
    const Image img = renderOnGpu(*ctx_, setup).image;
    EXPECT_NEAR(img.rgb[0], expected, 2e-3 * expected);
    EXPECT_NEAR(renderPixelOnCpu(setup, 0, 0)[0], expected, 2e-3 * expected);
  }
}

// Pixels of the middle row brighter than half the brightest. A small disc of even brightness blurred by a wider
// disc (defocus) or a line segment (motion) is at half its peak where the small disc's centre reaches the edge
// of the blur: the width is the blur's diameter or length, whatever the small disc's size.
int litWidth(const Image& img) {
  const int y = img.height / 2;
  float peak = 0;
  for (int x = 0; x < img.width; ++x) peak = std::max(peak, img.rgb[3 * (std::size_t(y) * img.width + x)]);
  int n = 0;
  for (int x = 0; x < img.width; ++x) n += img.rgb[3 * (std::size_t(y) * img.width + x)] > 0.5f * peak;
  return n;
}

// A point at depth z seen through a thin lens of radius A focused at F blurs into a disc of diameter
// 2A·|1 − F/z| on the focus plane; the image spans 2F·tan(fov/2) there.
TEST_F(RenderGpu, OutOfFocusPointBlursIntoTheCircleOfConfusion) {
  Scene s;
  s.file = s.name = "bokeh";
  s.camera.position = {0, 0, 0}, s.camera.target = {0, 0, -1};
  s.camera.fovY = 20, s.camera.width = s.camera.height = 96;
  const double a = 0.25, f = 4, z = 10, radius = 0.1;
  s.camera.apertureRadius = a, s.camera.focusDistance = f;
  s.shapes = {sphere({0, 0, -z}, radius, {0, 0, 0}, {1000, 1000, 1000})};
  const double pixelsPerUnit = s.camera.height / (2 * f * std::tan(s.camera.fovY * std::numbers::pi / 360));
  const double expected = 2 * a * std::abs(1 - f / z) * pixelsPerUnit;
  const Image img = renderOnGpu(*ctx_, setupOf(s, "sobol.owen", 256)).image;
  EXPECT_NEAR(litWidth(img), expected, 1.5) << "expected diameter " << expected << " px";
}

// A sphere moving at v over a shutter T smears over v·T.
TEST_F(RenderGpu, MovingShapeSmearsOverVelocityTimesShutter) {
  Scene s;
  s.file = s.name = "smear";
  s.camera.position = {0, 0, 0}, s.camera.target = {0, 0, -1};
  s.camera.fovY = 30, s.camera.width = s.camera.height = 96;
  s.camera.shutterOpen = 0.25, s.camera.shutterClose = 0.75;
  const double v = 3, z = 8, radius = 0.05, t = 0.5;
  Shape ball = sphere({-v * t / 2, 0, -z}, radius, {0, 0, 0}, {1, 1, 1});
  ball.velocity = {v, 0, 0};
  s.shapes = {ball};
  const double pixelsPerUnit = s.camera.height / (2 * z * std::tan(s.camera.fovY * std::numbers::pi / 360));
  const double expected = v * t * pixelsPerUnit;
  const Image img = renderOnGpu(*ctx_, setupOf(s, "jitter", 256)).image;
  EXPECT_NEAR(litWidth(img), expected, 1.5) << "expected streak " << expected << " px";
}

// ---- estimate ranges: what render shards compute (docs/shards.md) ----

// Every effect on, an uneven spp, and 70 rows: two bands of rows.
RenderSetup rangeSetup(const std::string& key = "jitter") {
  Scene scene = testScene(16);
  scene.camera.height = 70;
  scene.camera.apertureRadius = 0.2, scene.camera.focusDistance = 3;
  scene.lights.push_back(discLight({0, 3, 0}, 0.8, {4, 4, 4}));
  scene.camera.shutterClose = 1, scene.shapes[1].velocity = {0.6, 0, 0};
  return setupOf(scene, key, 9);
}

bool bitwiseEqual(const PixelStats& a, const PixelStats& b) {
  return a.width == b.width && a.height == b.height && a.count == b.count && a.values.size() == b.values.size() &&
         std::memcmp(a.values.data(), b.values.data(), a.values.size() * sizeof(double)) == 0;
}

// A range's state is the Welford fold of its estimates, each the one any other range computes for it: estimates
// rendered one by one and folded on the host give the range's state bit for bit.
TEST_F(RenderGpu, ARangeIsItsEstimatesFoldedInOrder) {
  const RenderSetup setup = rangeSetup();
  GpuRenderer renderer(*ctx_);
  const GpuRender range = renderer.render(setup, {2, 5});
  EXPECT_EQ(range.stats.count, 5);
  PixelStats folded = range.stats;
  std::fill(folded.values.begin(), folded.values.end(), 0.0);
  for (int e = 2; e < 7; ++e) {
    const GpuRender one = renderer.render(setup, {e, 1});
    ASSERT_EQ(one.stats.count, 1);
    for (std::size_t i = 0; i < one.stats.values.size(); i += 2) {
      EXPECT_EQ(one.stats.values[i + 1], 0.0);  // one estimate has no spread
      addEstimate(&folded.values[i], one.stats.values[i], double(e - 1));
    }
  }
  EXPECT_TRUE(bitwiseEqual(folded, range.stats));
  EXPECT_TRUE(bitwiseEqual(range.image, range.stats.image()));
}

// Split into parts and folded with Chan's update, the state is the whole render's up to the rounding of the
// updates (largest difference of each quantity over its largest magnitude), and the same split twice is bitwise.
TEST_F(RenderGpu, PartsFoldToTheWholeRender) {
  const RenderSetup setup = rangeSetup();
  GpuRenderer renderer(*ctx_);
  const GpuRender whole = renderer.render(setup);
  EXPECT_TRUE(bitwiseEqual(renderInParts(renderer, setup, {0, 9}, 1).stats, whole.stats));
  for (int parts : {2, 3, 9}) {
    SCOPED_TRACE(parts);
    const GpuRender split = renderInParts(renderer, setup, {0, 9}, parts);
    ASSERT_EQ(split.stats.count, 9);
    for (int q = 0; q < 2; ++q) {  // mean, m2
      double largest = 0, worst = 0;
      for (std::size_t i = std::size_t(q); i < whole.stats.values.size(); i += 2) {
        largest = std::max(largest, std::abs(whole.stats.values[i]));
        worst = std::max(worst, std::abs(split.stats.values[i] - whole.stats.values[i]));
      }
      EXPECT_GT(largest, 0);
      EXPECT_LE(worst, 1e-13 * largest) << (q ? "m2" : "mean");
    }
    // A split of parts 1 … n − 1 folded onto part 0 by hand is the same fold.
    PixelStats byHand;
    for (int p = 0; p < parts; ++p) {
      const GpuRender r = renderer.render(setup, partRange(9, p, parts));
      if (p == 0)
        byHand = r.stats;
      else
        mergeInto(byHand, r.stats);
    }
    EXPECT_TRUE(bitwiseEqual(byHand, split.stats));
  }
}

// A range against the twin's same range: the means as a whole render is checked, and the m2 of every pixel
// whose estimates agree (no estimate flipped across an edge) within fp32 rounding of the estimates.
TEST_F(RenderGpu, ARangeMatchesTheTwinsRange) {
  GpuRenderer renderer(*ctx_);  // the same effects, so one pipeline
  for (const char* key : {"jitter", "sobol.owen", "random"}) {
    SCOPED_TRACE(key);
    const RenderSetup setup = rangeSetup(key);
    const RealizationRange range{3, 4};
    const GpuRender r = renderer.render(setup, range);
    const TwinComparison c = compareWithTwin(setup, r.image, 0, range);
    EXPECT_EQ(c.mismatches, 0) << "largest difference " << c.maxDiff;
    EXPECT_LE(16 * c.flips, c.pixels);
    int checked = 0;
    for (int y = 0; y < r.stats.height; y += 3)
      for (int x = 0; x < r.stats.width; x += 3) {
        const auto twin = renderPixelStatsOnCpu(setup, x, y, range);
        const double* s = &r.stats.values[6 * (std::size_t(y) * r.stats.width + x)];
        bool agree = true;
        for (int k = 0; k < 3; ++k)
          agree = agree && std::abs(s[2 * k] - twin[2 * k]) <= 1e-5 * std::max(1.0, twin[2 * k]);
        if (!agree) continue;
        ++checked;
        for (int k = 0; k < 3; ++k)
          EXPECT_NEAR(s[2 * k + 1], twin[2 * k + 1], 1e-4 * std::max(1.0, twin[2 * k + 1])) << x << "," << y;
      }
    EXPECT_GT(checked, 100);
  }
}

}  // namespace
}  // namespace stochspec
