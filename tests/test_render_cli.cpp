// `stochspec render` end to end: --explain, a tiny render with its manifest and cached reference, and the
// documented failures for bad scene files (exit code, one `stochspec: file:line:` line, nothing written).
#include <nlohmann/json.hpp>

#include "cli_harness.h"

namespace stochspec {
namespace {

class RenderCli : public CliTest {
 protected:
  RenderCli() : CliTest("stochspec-render-") {}
};

const std::string kScene = R"(name = "tiny"
light_samples = 4
[camera]
position = [0, 1, 4]
target = [0, 0, 0]
fov = 40
resolution = [16, 16]
aperture = 0.1
[[sphere]]
center = [0, 0, 0]
radius = 0.8
albedo = [0.8, 0.8, 0.8]
[[light]]
type = "disc"
center = [0, 3, 0]
normal = [0, -1, 0]
radius = 0.5
radiance = [5, 5, 5]
)";

TEST_F(RenderCli, ExplainNamesEffectsAndDomainsAndWritesNothing) {
  const Outcome r = run("render " + quoted(write("tiny.toml", kScene)) + " -s sobol.owen --explain" + outArg());
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.out,
            "effect antialiasing on estimates spread over each pixel's footprint\n"
            "effect defocus on aperture radius 0.1 > 0, focus distance 4.12311\n"
            "effect soft-shadows on disc light (line 13) has area: 4 visibility rays per estimate\n"
            "effect motion-blur off nothing moves\n"
            "domain pixel dims 0-1 strategy sobol.owen\n"
            "domain lens dims 2-3 strategy sobol.owen\n"
            "domain light dims 4-5 strategy sobol.owen\n");
  EXPECT_EQ(outputFiles(), 0u);
}

TEST_F(RenderCli, RendersWithAManifestAndACachedReference) {
  const std::string scene = quoted(write("tiny.toml", kScene));
  const std::string args = "render " + scene + " -s jitter --spp 4 --reference-spp 16" + outArg();
  Outcome r = run(args);
  ASSERT_EQ(r.code, 0) << r.err;
  for (const char* ext : {".exr", ".png", ".json"})
    EXPECT_TRUE(fs::exists(out_ / (std::string("tiny-jitter-4spp") + ext)));
  nlohmann::json m = nlohmann::json::parse(readAll(out_ / "tiny-jitter-4spp.json"));
  EXPECT_TRUE(m["check"]["passed"].get<bool>());
  EXPECT_GT(m["mse"].get<double>(), 0);
  EXPECT_GT(m["render_ms"].get<double>(), 0);
  EXPECT_FALSE(m["reference"]["cached"].get<bool>());
  EXPECT_EQ(m["sampling"]["domains"].size(), 3u);
  r = run(args);
  ASSERT_EQ(r.code, 0) << r.err;
  m = nlohmann::json::parse(readAll(out_ / "tiny-jitter-4spp.json"));
  EXPECT_TRUE(m["reference"]["cached"].get<bool>());
}

TEST_F(RenderCli, BadScenesFailWithFileAndLine) {
  struct Case {
    std::string text, mustContain;
    int code;
  };
  const std::string noCamera = kScene.substr(0, kScene.find("[camera]")) + kScene.substr(kScene.find("[[sphere]]"));
  auto replace = [](std::string s, const std::string& from, const std::string& to) {
    return s.replace(s.find(from), from.size(), to);
  };
  const Case cases[] = {
      {replace(kScene, "fov = 40", "fov = 40\nzoom = 2"), ":7: unknown key 'zoom'", 2},
      {replace(kScene, "radius = 0.8", "radius = -0.8"), ":11: ", 2},
      {replace(kScene, "[16, 16]", "[0, 16]"), ":7: ", 2},
      {noCamera, ":1: missing [camera]", 2},
      {replace(kScene, "fov = 40", "fov = = 40"), ":6: ", 3},
  };
  for (const Case& c : cases) {
    const std::string file = write("bad.toml", c.text).string();
    expectFailure("render " + quoted(file) + outArg(), c.code, file + c.mustContain);
    expectFailure("render " + quoted(file) + " --explain", c.code, file + c.mustContain);
  }
}

TEST_F(RenderCli, StrategiesThatCannotSampleADomainFailBeforeRendering) {
  const std::string scene = quoted(write("tiny.toml", kScene));
  expectFailure("render " + scene + " -s jitter --spp 8" + outArg(), 2, "square number");
  expectFailure("render " + scene + " -s nosuch" + outArg(), 2);
  expectFailure("render " + scene + " -s poisson.maximal --effect motion-blur=on" + outArg(), 2,
                "domain 'time' (strategy poisson.maximal) has no 1D form");
  expectFailure("render " + scene + " --effect bloom=on" + outArg(), 2, "unknown effect");
  expectFailure("render " + scene + " --domain shutter=random" + outArg(), 2, "unknown domain");
}

}  // namespace
}  // namespace stochspec
