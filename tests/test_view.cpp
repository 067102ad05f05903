// `stochspec view` end to end: under an Xvfb server the test starts itself (xvfb-run -a), on lavapipe with the
// validation layer on. A scripted session saves, switches statistic and strategy and resizes; its EXRs must equal
// the headless `spectrum` output byte for byte and its screenshots must show those EXRs through the colormap.
// Minimising and restoring run under a small window manager (tests/test_view_wm.cpp). Also: the headless verbs
// load no X library, and `view` without a display exits with the documented code.
#include <png.h>

#include <cstring>

#include "cli_harness.h"
#include "common/error.h"
#include "io/spectrum_files.h"
#include "view_shared.h"

namespace stochspec {
namespace {

struct Png {
  int width = 0, height = 0;
  std::vector<std::uint8_t> rgb;
  const std::uint8_t* at(int x, int y) const {
    return &rgb[3 * (std::size_t(y) * std::size_t(width) + std::size_t(x))];
  }
};

Png readPng(const fs::path& path) {
  png_image image;
  std::memset(&image, 0, sizeof image);
  image.version = PNG_IMAGE_VERSION;
  Png p;
  if (!png_image_begin_read_from_file(&image, path.c_str())) return p;
  image.format = PNG_FORMAT_RGB;
  p.width = int(image.width), p.height = int(image.height);
  p.rgb.resize(PNG_IMAGE_SIZE(image));
  if (!png_image_finish_read(&image, nullptr, p.rgb.data(), 0, nullptr)) p = Png{};
  return p;
}

// Colour at window pixel (x, y) compared with the colormap at t, each channel within 1 (the device's log2 may
// round differently from the host's).
::testing::AssertionResult colourIs(const Png& png, int x, int y, float t) {
  const std::uint8_t* c = png.at(x, y);
  for (std::uint32_t i = 0; i < 3; ++i) {
    const int want = int(gpu::colormapByte(t, i));
    if (std::abs(int(c[i]) - want) > 1)
      return ::testing::AssertionFailure() << "pixel (" << x << ", " << y << ") channel " << i << " is " << int(c[i])
                                           << ", expected " << want << " (colormap at " << t << ")";
  }
  return ::testing::AssertionSuccess();
}

class ViewTest : public CliTest {
 protected:
  ViewTest() : CliTest("stochspec-view-test-") {}

  // `stochspec ARGS` under a fresh Xvfb (and `wrapper`, e.g. the window manager); a server that does not start
  // fails the test with its log.
  Outcome underXvfb(const std::string& args, const std::string& wrapper = "") const {
    const fs::path xlog = dir_ / "logs" / "xvfb";
    Outcome o = run(args, "xvfb-run -a -e " + quoted(xlog) + " -s '-screen 0 1280x1024x24' " + wrapper +
                              " env STOCHSPEC_VALIDATION=1 ");
    if (o.code != 0) ADD_FAILURE() << "Xvfb log:\n" << readAll(xlog);
    return o;
  }
};

// A screenshot of statistic `show` shows `stats` through the colormap: image pixels above the radial overlay, the
// DC block, the legend's ends.
void expectShows(const Png& png, const SpectrumStats& stats, std::uint32_t show, const char* name) {
  const std::vector<double>* channels[] = {&stats.periodogram, &stats.amplitude, &stats.variance};
  const int side = gpu::imageSide(png.width, png.height), x0 = gpu::imageX0(), y0 = gpu::imageY0();
  const float lo = gpu::kShowLo[show], hi = gpu::kShowHi[show];
  int checked = 0;
  for (int y = y0 + 3; y < y0 + side * 3 / 4 - 3; y += 37)
    for (int x = x0 + 3; x < x0 + side - 3; x += 41) {
      const int ix = gpu::imageIndex(x, x0, side, stats.k), iy = gpu::imageIndex(y, y0, side, stats.k);
      const float v = float((*channels[show])[std::size_t(iy) * std::size_t(stats.k) + std::size_t(ix)]);
      EXPECT_TRUE(colourIs(png, x, y, gpu::logPosition(v, lo, hi))) << name;
      ++checked;
    }
  EXPECT_GT(checked, 30);
  int dc = x0;
  while (gpu::imageIndex(dc, x0, side, stats.k) < stats.k / 2) ++dc;
  // S(0) = 1 in every realization: the top of the map, except N·V(S), which is 0 there.
  EXPECT_TRUE(colourIs(png, dc + 1, y0 + (dc - x0) + 1, show == 2 ? 0.0f : 1.0f)) << name << ": DC";
  const int legend = gpu::legendX0(side) + gpu::kLegendBar / 2;
  EXPECT_TRUE(colourIs(png, legend, y0, 1.0f)) << name << ": legend top";
  EXPECT_TRUE(colourIs(png, legend, y0 + side - 1, 0.0f)) << name << ": legend bottom";
}

TEST_F(ViewTest, HeadlessVerbsLoadNoXLibrary) {
  const Outcome o = run("spectrum -s jitter -n 64 -m 2 -r 16 --out " + quoted(out_), "env LD_DEBUG=libs ");
  ASSERT_EQ(o.code, 0) << o.err;
  ASSERT_NE(o.err.find("libvulkan.so"), std::string::npos) << "LD_DEBUG=libs reported no libraries";
  EXPECT_EQ(o.err.find("libX11.so"), std::string::npos) << "spectrum loaded libX11";
  EXPECT_EQ(o.err.find("libglfw"), std::string::npos) << "spectrum loaded GLFW";
  // The control: the viewer, which links GLFW, does load it, so the check above can see a load.
  const Outcome v = run("view --help", "env LD_DEBUG=libs ");
  ASSERT_EQ(v.code, 0) << v.err;
  EXPECT_NE(v.err.find("libX11.so"), std::string::npos);
}

TEST_F(ViewTest, WithoutDisplayExitsNoDevice) {
  const Outcome o = run("view -s jitter -n 64 -r 16", "env -u DISPLAY ");
  EXPECT_EQ(o.code, int(Exit::noDevice)) << o.err;
  EXPECT_NE(o.err.find("DISPLAY is unset"), std::string::npos) << o.err;
  EXPECT_EQ(outputFiles(), 0u);
}

TEST_F(ViewTest, ScriptedSessionMatchesHeadlessRuns) {
  const fs::path script = dir_ / "session.script";
  // jitter: save with each statistic shown; then the next strategy (gjitter at σ = 0.25), save; resize, save;
  // σ + 0.05 and N ÷ 4, save.
  std::ofstream(script) << "done\nkey s\nkey 2\nkey s\nkey 3\nkey s\nkey 4\nkey s\nkey 1\n"
                           "key ]\ndone\nkey s\nresize 500 420\nwait 0.5\nkey s\nkey .\nkey -\ndone\nkey s\nkey q\n";
  const std::string settings = " -n 256 -m 6 -r 64 --seed 7";
  const fs::path live = out_ / "view", headless = out_ / "headless";
  const Outcome o =
      underXvfb("view -s jitter" + settings + " --size 640x480 --script " + quoted(script) + " --out " + quoted(live));
  ASSERT_EQ(o.code, 0) << o.err;
  EXPECT_EQ(o.err.find("validation"), std::string::npos) << o.err;
  for (const char* key : {"jitter", "gjitter:0.25"}) {
    const Outcome h = run("spectrum -s " + std::string(key) + settings + " --out " + quoted(headless));
    ASSERT_EQ(h.code, 0) << h.err;
  }
  const Outcome h = run("spectrum -s gjitter:0.3 -n 64 -m 6 -r 64 --seed 7 --out " + quoted(headless));
  ASSERT_EQ(h.code, 0) << h.err;
  for (const char* stem : {"jitter", "gjitter_0.25", "gjitter_0.3"}) {
    for (const char* ext : {".exr", ".radial.csv", ".json"}) EXPECT_TRUE(fs::exists(live / (stem + std::string(ext))));
    ASSERT_TRUE(fs::exists(headless / (stem + std::string(".exr"))));
    EXPECT_EQ(readAll(live / (stem + std::string(".exr"))), readAll(headless / (stem + std::string(".exr"))))
        << stem << ".exr differs from the headless run's";
  }

  // The screenshots show the EXR through the colormap.
  const SpectrumStats stats = readSpectrumExr(live / "jitter.exr");
  const char* names[] = {"periodogram", "amplitude", "variance"};
  for (std::uint32_t show = 0; show < 3; ++show) {
    const Png png = readPng(live / ("jitter." + std::string(names[show]) + ".png"));
    ASSERT_EQ(png.width, 640) << names[show];
    ASSERT_EQ(png.height, 480);
    expectShows(png, stats, show, names[show]);
  }
  EXPECT_TRUE(fs::exists(live / "jitter.points.png"));

  // The saved EXR in `view FILE.exr` shows the same image as the live run did.
  const fs::path again = dir_ / "again.script";
  std::ofstream(again) << "key s\nkey q\n";
  const Outcome f = underXvfb("view --size 640x480 --script " + quoted(again) + " --out " + quoted(out_ / "file") +
                              " " + quoted(live / "jitter.exr"));
  ASSERT_EQ(f.code, 0) << f.err;
  const Png fromLive = readPng(live / "jitter.periodogram.png"),
            fromFile = readPng(out_ / "file" / "jitter.periodogram.png");
  ASSERT_EQ(fromFile.width, 640);
  const int side = gpu::imageSide(640, 480);
  for (int y = gpu::imageY0(); y < gpu::imageY0() + side; ++y)
    ASSERT_EQ(std::memcmp(fromLive.at(gpu::imageX0(), y), fromFile.at(gpu::imageX0(), y), 3 * std::size_t(side)), 0)
        << "row " << y;
  const Png resized = readPng(live / "gjitter_0.25.periodogram.png");
  EXPECT_EQ(resized.width, 500);
  EXPECT_EQ(resized.height, 420);
}

TEST_F(ViewTest, MinimisedWindowKeepsAccumulatingAndRestores) {
  // Paused at M = 0, minimised, resumed: all M realizations accumulate while minimised, where `s` saves the files
  // but no PNG. Restored, the window is drawn again on a new swapchain and `s` captures it.
  const fs::path script = dir_ / "minimise.script";
  std::ofstream(script) << "key space\niconify\nkey space\ndone\nkey s\nrestore\nkey s\nkey q\n";
  const std::string settings = " -s jitter -n 256 -m 40 -r 64 --seed 3";
  const fs::path live = out_ / "view", headless = out_ / "headless";
  const Outcome o =
      underXvfb("view" + settings + " --size 640x480 --script " + quoted(script) + " --out " + quoted(live),
                quoted(STOCHSPEC_VIEW_WM));
  ASSERT_EQ(o.code, 0) << o.err;
  EXPECT_EQ(o.err.find("validation"), std::string::npos) << o.err;
  const std::size_t minimised = o.err.find("saved " + (live / "jitter").string() + " (no PNG while minimised)"),
                    restored = o.err.find("saved " + (live / "jitter.periodogram.png").string());
  ASSERT_NE(minimised, std::string::npos) << "the window was not minimised when `s` saved:\n" << o.err;
  ASSERT_NE(restored, std::string::npos) << o.err;
  EXPECT_LT(minimised, restored);
  const Outcome h = run("spectrum" + settings + " --out " + quoted(headless));
  ASSERT_EQ(h.code, 0) << h.err;
  EXPECT_EQ(readAll(live / "jitter.exr"), readAll(headless / "jitter.exr"));
  const Png png = readPng(live / "jitter.periodogram.png");
  ASSERT_EQ(png.width, 640);
  expectShows(png, readSpectrumExr(live / "jitter.exr"), gpu::kShowPeriodogram, "after restore");
}

// `view A.exr B.exr`: `]` steps to the next file, whose image `s` captures; then the window manager closes the
// window as its close button would, once that screenshot exists, and the viewer ends at once (the script's
// second save, 20 s later, never happens), with no validation message.
TEST_F(ViewTest, FilesStepAndTheWindowManagerClosesTheWindow) {
  const fs::path saved = out_ / "saved";
  for (const char* key : {"jitter", "random"}) {
    const Outcome h = run("spectrum -s " + std::string(key) + " -n 64 -m 4 -r 64 --out " + quoted(saved));
    ASSERT_EQ(h.code, 0) << h.err;
  }
  const fs::path script = dir_ / "files.script", shot = out_ / "view" / "random.periodogram.png";
  std::ofstream(script) << "key ]\nkey s\nwait 20\nkey 2\nkey s\nkey q\n";
  const Outcome o = underXvfb("view --size 640x480 --script " + quoted(script) + " --out " + quoted(out_ / "view") +
                                  " " + quoted(saved / "jitter.exr") + " " + quoted(saved / "random.exr"),
                              quoted(STOCHSPEC_VIEW_WM) + " --close-when " + quoted(shot));
  ASSERT_EQ(o.code, 0) << o.err;
  EXPECT_EQ(o.err.find("validation"), std::string::npos) << o.err;
  ASSERT_TRUE(fs::exists(shot)) << o.err;
  EXPECT_FALSE(fs::exists(out_ / "view" / "jitter.periodogram.png")) << "saved before stepping to the next file";
  EXPECT_FALSE(fs::exists(out_ / "view" / "random.amplitude.png")) << "the window manager's close was ignored";
  expectShows(readPng(shot), readSpectrumExr(saved / "random.exr"), gpu::kShowPeriodogram, "the second file");
}

}  // namespace
}  // namespace stochspec
