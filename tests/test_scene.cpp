// Scene files (host/render/scene.cpp): what a valid file yields, and for each kind of mistake the exit code and
// the `file:line:` of the offending key. PNG output (host/io/png_file.cpp): bytes as libpng reads them back.
#include <gtest/gtest.h>
#include <png.h>
#include <unistd.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "common/error.h"
#include "io/png_file.h"
#include "render/scene.h"
#include "temp_dir.h"

namespace stochspec {
namespace {

class SceneTest : public TempDirTest {
 protected:
  std::string write(const std::string& name, const std::string& text) const {
    return TempDirTest::write(name, text).string();
  }

  // Loads `text` and expects Error(code) whose message starts with "<file>:<line>: " and contains `part`.
  void expectError(const std::string& text, Exit code, long line, const std::string& part) const {
    const std::string file = write("bad.toml", text);
    try {
      loadScene(file);
      ADD_FAILURE() << "expected an Error for:\n" << text;
    } catch (const Error& e) {
      const std::string message = e.what();
      EXPECT_EQ(e.code(), code) << message;
      EXPECT_EQ(message.rfind(file + ":" + std::to_string(line) + ": ", 0), 0u) << message;
      EXPECT_NE(message.find(part), std::string::npos) << message;
      EXPECT_EQ(message.find('\n'), std::string::npos) << message;
    }
  }
};

// A minimal valid scene to which each bad case appends or prepends one mistake.
const std::string kCamera = R"([camera]
position = [0, 1, 5]
target = [0, 1, 0]
fov = 40
resolution = [8, 4]
)";
const std::string kSphere = R"([[sphere]]
center = [0, 0, 0]
radius = 1
)";

TEST_F(SceneTest, ValidFileRoundTripsEveryField) {
  const std::string file = write("fig8-soft-shadow.toml", R"(name = "soft"
background = [0.1, 0.2, 0.3]
light_samples = 16

[camera]
position = [0, 4, 6]
target = [0, 0, 0]
up = [0, 0, 2]
fov = 35.5
resolution = [128, 64]
aperture = 0.25
focus_distance = 5.5
shutter = [1.0, 3.0]

[[sphere]]
center = [0, 1, 0]
radius = 0.5
albedo = [0.5, 0.25, 1]
emission = [1, 2, 3]
velocity = [1, 0, 0]
name = "ball"

[[quad]]
corner = [-5, 0, -5]
edge1 = [10, 0, 0]
edge2 = [0, 0, 10]
end = [-5, 2, -5]

[[sphere]]
center = [2, 1, 0]
radius = 1

[[disc]]
center = [0, 3, 0]
normal = [0, -2, 0]
radius = 0.75

[[light]]
type = "point"
position = [1, 5, 1]
intensity = [10, 10, 10]

[[light]]
type = "disc"
center = [0, 4, 0]
normal = [0, 0, -3]
radius = 0.5
radiance = [4, 5, 6]

[[light]]
type = "quad"
corner = [-1, 4, -1]
edge1 = [2, 0, 0]
edge2 = [0, 0, 2]
radiance = [7, 8, 9]
)");
  const Scene s = loadScene(file);
  EXPECT_EQ(s.file, file);
  EXPECT_EQ(s.name, "soft");
  EXPECT_EQ(s.background, (Vec3{0.1, 0.2, 0.3}));
  EXPECT_EQ(s.lightSamples, 16);

  const Camera& c = s.camera;
  EXPECT_EQ(c.position, (Vec3{0, 4, 6}));
  EXPECT_EQ(c.target, (Vec3{0, 0, 0}));
  EXPECT_EQ(c.up, (Vec3{0, 0, 2}));
  EXPECT_EQ(c.fovY, 35.5);
  EXPECT_EQ(c.width, 128);
  EXPECT_EQ(c.height, 64);
  EXPECT_EQ(c.apertureRadius, 0.25);
  EXPECT_EQ(c.focusDistance, 5.5);
  EXPECT_EQ(c.shutterOpen, 1.0);
  EXPECT_EQ(c.shutterClose, 3.0);

  // Shapes in file order, whatever their kind.
  ASSERT_EQ(s.shapes.size(), 4u);
  const Shape& ball = s.shapes[0];
  EXPECT_EQ(ball.kind, ShapeKind::sphere);
  EXPECT_EQ(ball.center, (Vec3{0, 1, 0}));
  EXPECT_EQ(ball.radius, 0.5);
  EXPECT_EQ(ball.albedo, (Vec3{0.5, 0.25, 1}));
  EXPECT_EQ(ball.emission, (Vec3{1, 2, 3}));
  EXPECT_EQ(ball.velocity, (Vec3{1, 0, 0}));
  EXPECT_EQ(ball.name, "ball");
  EXPECT_EQ(ball.line, 15);

  const Shape& floor = s.shapes[1];
  EXPECT_EQ(floor.kind, ShapeKind::quad);
  EXPECT_EQ(floor.center, (Vec3{-5, 0, -5}));
  EXPECT_EQ(floor.edge1, (Vec3{10, 0, 0}));
  EXPECT_EQ(floor.edge2, (Vec3{0, 0, 10}));
  EXPECT_EQ(floor.albedo, (Vec3{0.8, 0.8, 0.8}));
  EXPECT_EQ(floor.emission, (Vec3{0, 0, 0}));
  EXPECT_EQ(floor.velocity, (Vec3{0, 1, 0}));  // (end − corner) / (close − open)
  EXPECT_EQ(floor.name, "quad 1");
  EXPECT_EQ(floor.line, 23);

  EXPECT_EQ(s.shapes[2].kind, ShapeKind::sphere);
  EXPECT_EQ(s.shapes[2].name, "sphere 2");
  EXPECT_EQ(s.shapes[2].velocity, (Vec3{0, 0, 0}));
  EXPECT_EQ(s.shapes[2].line, 29);

  const Shape& disc = s.shapes[3];
  EXPECT_EQ(disc.kind, ShapeKind::disc);
  EXPECT_EQ(disc.center, (Vec3{0, 3, 0}));
  EXPECT_EQ(disc.normal, (Vec3{0, -1, 0}));
  EXPECT_EQ(disc.radius, 0.75);
  EXPECT_EQ(disc.name, "disc 1");

  ASSERT_EQ(s.lights.size(), 3u);
  EXPECT_EQ(s.lights[0].kind, LightKind::point);
  EXPECT_FALSE(s.lights[0].area());
  EXPECT_EQ(s.lights[0].position, (Vec3{1, 5, 1}));
  EXPECT_EQ(s.lights[0].intensity, (Vec3{10, 10, 10}));
  EXPECT_EQ(s.lights[0].line, 38);
  EXPECT_EQ(s.lights[1].kind, LightKind::disc);
  EXPECT_TRUE(s.lights[1].area());
  EXPECT_EQ(s.lights[1].position, (Vec3{0, 4, 0}));
  EXPECT_EQ(s.lights[1].normal, (Vec3{0, 0, -1}));
  EXPECT_EQ(s.lights[1].radius, 0.5);
  EXPECT_EQ(s.lights[1].intensity, (Vec3{4, 5, 6}));
  EXPECT_EQ(s.lights[2].kind, LightKind::quad);
  EXPECT_EQ(s.lights[2].position, (Vec3{-1, 4, -1}));
  EXPECT_EQ(s.lights[2].edge1, (Vec3{2, 0, 0}));
  EXPECT_EQ(s.lights[2].edge2, (Vec3{0, 0, 2}));
  EXPECT_EQ(s.lights[2].intensity, (Vec3{7, 8, 9}));
}

TEST_F(SceneTest, Defaults) {
  const std::string file = write("plain.toml", kCamera + kSphere);
  const Scene s = loadScene(file);
  EXPECT_EQ(s.name, "plain");
  EXPECT_EQ(s.background, (Vec3{0, 0, 0}));
  EXPECT_EQ(s.lightSamples, 1);
  EXPECT_EQ(s.camera.up, (Vec3{0, 1, 0}));
  EXPECT_EQ(s.camera.apertureRadius, 0);
  EXPECT_EQ(s.camera.focusDistance, 5);  // |target − position|
  EXPECT_EQ(s.camera.shutterOpen, 0);
  EXPECT_EQ(s.camera.shutterClose, 0);
  ASSERT_EQ(s.shapes.size(), 1u);
  EXPECT_EQ(s.shapes[0].name, "sphere 1");
  EXPECT_EQ(s.shapes[0].albedo, (Vec3{0.8, 0.8, 0.8}));
  EXPECT_TRUE(s.lights.empty());
  // `end` at the start needs no shutter.
  EXPECT_NO_THROW(loadScene(write("still.toml", kCamera + kSphere + "end = [0, 0, 0]\n")));
  // Lights alone make a scene.
  EXPECT_NO_THROW(loadScene(write("lit.toml", kCamera + "[[light]]\ntype = \"point\"\nposition = [0, 2, 0]\n"
                                                        "intensity = [1, 1, 1]\n")));
}

TEST_F(SceneTest, UnknownKeys) {
  expectError("colour = [1, 1, 1]\n" + kCamera + kSphere, Exit::usage, 1, "unknown key 'colour'");
  expectError(kCamera + "fov_y = 30\n" + kSphere, Exit::usage, 6, "allowed: position, target, up, fov");
  expectError(kCamera + kSphere + "radiance = [1, 1, 1]\n", Exit::usage, 9, "unknown key 'radiance' in [[sphere]]");
  expectError(kCamera + "[[light]]\ntype = \"point\"\nposition = [0, 2, 0]\nradius = 1\nintensity = [1, 1, 1]\n",
              Exit::usage, 9, "unknown key 'radius' in [[light]]");
  expectError(kCamera + kSphere + "[cube]\nsize = 1\n", Exit::usage, 9, "unknown table [cube]");
  expectError(kCamera + kSphere + "[[cube]]\nsize = 1\n", Exit::usage, 9, "unknown table [[cube]]");
  expectError(kCamera + "[sphere]\ncenter = [0, 0, 0]\nradius = 1\n", Exit::usage, 6, "write [[sphere]]");
}

TEST_F(SceneTest, BadValues) {
  expectError(kCamera + "[[sphere]]\ncenter = [0, 0, 0]\nradius = -1\n", Exit::usage, 8, "'radius' must be > 0");
  expectError(kCamera + "[[sphere]]\ncenter = [0, 0, 0]\n", Exit::usage, 6, "[[sphere]] needs 'radius'");
  expectError("[camera]\nposition = [0, 1, 5]\ntarget = [0, 1, 0]\nfov = 40\nresolution = [0, 4]\n" + kSphere,
              Exit::usage, 5, "'resolution'");
  expectError("[camera]\nposition = [0, 1, 5]\ntarget = [0, 1, 0]\nfov = 40\nresolution = [8.5, 4]\n" + kSphere,
              Exit::usage, 5, "'resolution'");
  expectError("[camera]\nposition = [0, 1, 5]\ntarget = [0, 1, 0]\nfov = 180\nresolution = [8, 4]\n" + kSphere,
              Exit::usage, 4, "'fov'");
  expectError("[camera]\nposition = [0, 1, 5]\ntarget = [0, 1, 5]\nfov = 40\nresolution = [8, 4]\n" + kSphere,
              Exit::usage, 3, "'target' must differ");
  expectError(
      "[camera]\nposition = [0, 1, 5]\ntarget = [0, 1, 0]\nup = [0, 0, 1]\nfov = 40\nresolution = [8, 4]\n" + kSphere,
      Exit::usage, 4, "parallel");
  expectError(kCamera + "shutter = [1, 0]\n" + kSphere, Exit::usage, 6, "'shutter'");
  expectError(kCamera + "aperture = -0.1\n" + kSphere, Exit::usage, 6, "'aperture'");
  expectError(kCamera + "[[sphere]]\ncenter = [0, 0]\nradius = 1\n", Exit::usage, 7, "array of 3 numbers");
  expectError(kCamera + "[[sphere]]\ncenter = [0, 0, \"x\"]\nradius = 1\n", Exit::usage, 7, "array of 3 numbers");
  expectError(kCamera + "[[sphere]]\ncenter = [0, 0, inf]\nradius = 1\n", Exit::usage, 7, "finite");
  expectError(kCamera + kSphere + "emission = [1, -1, 1]\n", Exit::usage, 9, "'emission' components must be ≥ 0");
  expectError(kCamera + kSphere + "albedo = [1, 1.5, 1]\n", Exit::usage, 9, "'albedo'");
  expectError("light_samples = 0\n" + kCamera + kSphere, Exit::usage, 1, "'light_samples'");
  expectError(kCamera + "[[disc]]\ncenter = [0, 0, 0]\nnormal = [0, 0, 0]\nradius = 1\n", Exit::usage, 8,
              "'normal' must be a nonzero vector");
  expectError(kCamera + "[[quad]]\ncorner = [0, 0, 0]\nedge1 = [1, 0, 0]\nedge2 = [-2, 0, 0]\n", Exit::usage, 9,
              "parallel");
  expectError(kCamera + "[[quad]]\ncorner = [0, 0, 0]\nedge1 = [0, 0, 0]\nedge2 = [0, 0, 1]\n", Exit::usage, 8,
              "'edge1' must be a nonzero vector");
}

TEST_F(SceneTest, Motion) {
  expectError(kCamera + "shutter = [0, 1]\n" + kSphere + "velocity = [1, 0, 0]\nend = [1, 0, 0]\n", Exit::usage, 11,
              "not both");
  expectError(kCamera + kSphere + "end = [1, 0, 0]\n", Exit::usage, 9, "'end' needs a shutter interval");
}

TEST_F(SceneTest, Lights) {
  expectError(kCamera + "[[light]]\ntype = \"spot\"\nposition = [0, 2, 0]\n", Exit::usage, 7,
              "unknown light type 'spot'");
  expectError(kCamera + "[[light]]\nposition = [0, 2, 0]\n", Exit::usage, 6, "[[light]] needs 'type'");
  expectError(kCamera + "[[light]]\ntype = \"point\"\nposition = [0, 2, 0]\n", Exit::usage, 6,
              "[[light]] needs 'intensity'");
  expectError(kCamera +
                  "[[light]]\ntype = \"disc\"\ncenter = [0, 2, 0]\nnormal = [0, -1, 0]\nradius = 1\n"
                  "radiance = [-1, 0, 0]\n",
              Exit::usage, 11, "'radiance' components must be ≥ 0");
}

TEST_F(SceneTest, MissingCameraEmptySceneAndSyntax) {
  expectError("name = \"x\"\n\n" + kSphere, Exit::usage, 1, "missing [camera]");
  expectError(kCamera, Exit::usage, 1, "no shapes and no lights");
  expectError(kCamera + kSphere + "radius = \n", Exit::input, 9, "");
  for (const fs::path& unreadable : {dir_ / "absent.toml", dir_}) {
    try {
      loadScene(unreadable.string());
      ADD_FAILURE() << "expected an Error for " << unreadable;
    } catch (const Error& e) {
      EXPECT_EQ(e.code(), Exit::input) << e.what();
      EXPECT_EQ(std::string(e.what()).rfind("cannot read scene " + unreadable.string(), 0), 0u) << e.what();
    }
  }
}

TEST(Png, SrgbByte) {
  EXPECT_EQ(srgbByte(0), 0);
  EXPECT_EQ(srgbByte(1), 255);
  EXPECT_EQ(srgbByte(0.5f), 188);
  EXPECT_EQ(srgbByte(-1), 0);
  EXPECT_EQ(srgbByte(7), 255);
  EXPECT_EQ(srgbByte(std::nanf("")), 0);
  EXPECT_EQ(srgbByte(0.001f), 3);  // the linear segment: 12.92 · 0.001 · 255 = 3.3
}

TEST(Png, WritesWhatLibpngReadsBack) {
  const fs::path path = fs::temp_directory_path() / ("stochspec-png-" + std::to_string(::getpid()) + ".png");
  const int width = 3, height = 2;
  const std::vector<float> rgb = {0, 0.5f, 1, 2, -1, 0.001f, 0.25f, 0.75f, 0.1f, 1, 1, 1, 0, 0, 0, 0.5f, 0.5f, 0.5f};
  writePng(path, width, height, rgb);

  png_image image;
  std::memset(&image, 0, sizeof image);
  image.version = PNG_IMAGE_VERSION;
  ASSERT_TRUE(png_image_begin_read_from_file(&image, path.c_str())) << image.message;
  image.format = PNG_FORMAT_RGB;
  EXPECT_EQ(image.width, png_uint_32(width));
  EXPECT_EQ(image.height, png_uint_32(height));
  std::vector<std::uint8_t> bytes(rgb.size());
  ASSERT_TRUE(png_image_finish_read(&image, nullptr, bytes.data(), 3 * width, nullptr)) << image.message;
  for (std::size_t i = 0; i < rgb.size(); ++i) EXPECT_EQ(bytes[i], srgbByte(rgb[i])) << i;
  fs::remove(path);
}

TEST(Png, UnwritableFolderIsAnOutputError) {
  try {
    writePng("/nonexistent-stochspec-dir/x.png", 1, 1, {0, 0, 0});
    ADD_FAILURE() << "expected an Error";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), Exit::output) << e.what();
  }
}

}  // namespace
}  // namespace stochspec
