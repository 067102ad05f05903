// `render --shard` and `merge`, end to end through the binary on lavapipe (docs/shards.md): a shard holds the
// per-pixel Welford state of its estimates, merge folds the shards with Chan's update in shard order, so merged
// shards write bitwise the image of the `--split n` render and, against a plain render, differ only by the fp64
// rounding of the folds (at most one fp32 step in the image); merge refuses what does not belong together and
// writes nothing.
#include <cmath>
#include <cstring>
#include <functional>

#include "io/image_files.h"
#include "render/pixel_stats.h"
#include "shard/state_file.h"
#include "shard_harness.h"
#include "test_scene.h"

namespace stochspec {
namespace {

// Every effect on (defocus, soft shadows with 4 visibility rays, motion blur), 8×6 pixels.
const std::string kScene = sceneToml({"tiny", 8, 6, 4, true, true});

// 7 estimates per pixel: uneven for n = 2 and 3, one each for n = 7.
const std::string kStem = "tiny-sobol.owen-7spp";

class RenderShard : public ShardCliTest {
 protected:
  RenderShard() : ShardCliTest(kStem) {}
  void SetUp() override {
    ShardCliTest::SetUp();
    scene_ = write("tiny.toml", kScene);
  }
  std::string render(const std::string& more = "") const {
    return "render " + quoted(scene_) + " -s sobol.owen --spp 7 --reference-spp 8" + more;
  }
  // Shard 1 of 2 of `args` alone, in `dir`.
  fs::path secondOfTwo(const std::string& args, const fs::path& dir, const std::string& stem = kStem) const {
    const Outcome r = run(args + " --shard 1/2 --out " + quoted(dir));
    EXPECT_EQ(r.code, 0) << r.err;
    return dir / (stem + ".shard-1-of-2.state");
  }
  void renderInto(const std::string& args, const fs::path& dir) const {
    const Outcome r = run(args + " --out " + quoted(dir));
    ASSERT_EQ(r.code, 0) << r.err;
  }
  fs::path scene_;
};

bool sameBytes(const fs::path& a, const fs::path& b) { return readAll(a) == readAll(b) && !readAll(a).empty(); }

TEST_F(RenderShard, MergedShardsAreBitwiseTheSplitRenderAndWithinOneFp32StepOfThePlainOne) {
  renderInto(render(), dir_ / "plain");
  const Image plain = readImageExr(dir_ / "plain" / (kStem + ".exr"));
  const auto plainManifest = nlohmann::json::parse(readAll(dir_ / "plain" / (kStem + ".json")));
  for (int n : {1, 2, 3, 7}) {
    SCOPED_TRACE("n = " + std::to_string(n));
    const std::string tag = std::to_string(n);
    const fs::path shardDir = dir_ / ("shards" + tag);
    std::vector<fs::path> files = shards(render(), n, shardDir);
    // The plain render's cached reference, beside the shards: merge finds it there.
    fs::copy(dir_ / "plain" / "reference", shardDir / "reference", fs::copy_options::recursive);
    renderInto(render(" --split " + tag), dir_ / ("split" + tag));
    std::reverse(files.begin(), files.end());  // the order they are named in does not matter
    const Outcome r = run("merge" + joined(files) + outArg(tag));
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_TRUE(sameBytes(out_ / tag / (kStem + ".exr"), dir_ / ("split" + tag) / (kStem + ".exr")));
    EXPECT_TRUE(sameBytes(out_ / tag / (kStem + ".png"), dir_ / ("split" + tag) / (kStem + ".png")));
    const Image merged = readImageExr(out_ / tag / (kStem + ".exr"));
    ASSERT_EQ(merged.rgb.size(), plain.rgb.size());
    // Both round an fp64 mean once; the means differ by the folds' rounding (≤ 1e-13 relative), so the images
    // by at most one fp32 step.
    for (std::size_t i = 0; i < plain.rgb.size(); ++i)
      EXPECT_LE(std::abs(merged.rgb[i] - plain.rgb[i]), std::ldexp(std::abs(plain.rgb[i]), -23)) << i;
    const auto manifest = nlohmann::json::parse(readAll(out_ / tag / (kStem + ".json")));
    const auto split = nlohmann::json::parse(readAll(dir_ / ("split" + tag) / (kStem + ".json")));
    EXPECT_EQ(manifest["shards"].size(), std::size_t(n));
    EXPECT_EQ(manifest["layout"]["parts"].get<int>(), n);
    EXPECT_FALSE(manifest.contains("device"));
    EXPECT_TRUE(manifest["check"]["passed"].get<bool>());
    EXPECT_TRUE(manifest["reference"]["cached"].get<bool>());
    EXPECT_EQ(manifest["mse"], split["mse"]);
    EXPECT_EQ(manifest["sampling"], plainManifest["sampling"]);
  }
}

// A shard is a version 2 state file of payload welford-image: per pixel, per channel, mean and m2 of its
// estimates, in fp64; folded by hand they are the merged image.
TEST_F(RenderShard, AShardHoldsItsEstimatesPerPixelWelfordState) {
  const std::vector<fs::path> files = shards(render(), 2, dir_ / "two");
  PixelStats folded{8, 6, 0, std::vector<double>(PixelStats::valuesFor(8, 6), 0.0)};
  for (int i = 0; i < 2; ++i) {
    const StateFile s = readStateFile(files[std::size_t(i)]);
    EXPECT_EQ(s.payload, kWelfordImage);
    EXPECT_EQ(s.manifest["kind"], "shard");
    EXPECT_EQ(s.manifest["shard"]["first"].get<int>(), i == 0 ? 0 : 3);
    EXPECT_EQ(s.manifest["shard"]["realizations"].get<int>(), i == 0 ? 3 : 4);
    EXPECT_EQ(s.manifest["config"]["spp"].get<int>(), 7);
    EXPECT_TRUE(s.manifest["check"]["passed"].get<bool>());
    ASSERT_EQ(s.pixels.size(), 6u * 8 * 6);
    for (std::size_t v = 1; v < s.pixels.size(); v += 2) EXPECT_GE(s.pixels[v], 0.0);  // m2
    mergeInto(folded, {8, 6, s.manifest["shard"]["realizations"].get<int>(), s.pixels});
  }
  const Outcome r = run("merge" + joined(files) + outArg());
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.err.find("no cached 8 spp reference"), std::string::npos) << r.err;
  const Image merged = readImageExr(out_ / (kStem + ".exr"));
  EXPECT_EQ(std::memcmp(merged.rgb.data(), folded.image().rgb.data(), merged.rgb.size() * sizeof(float)), 0);
  const auto manifest = nlohmann::json::parse(readAll(out_ / (kStem + ".json")));
  EXPECT_TRUE(manifest["mse"].is_null());
  EXPECT_FALSE(manifest["reference"]["cached"].get<bool>());
  EXPECT_TRUE(manifest["reference"].contains("absent"));
}

// Rewrites a shard's manifest (with a valid checksum): what a shard of another run would say.
void editManifest(const fs::path& file, const std::function<void(nlohmann::json&)>& edit, const fs::path& to) {
  StateFile f = readStateFile(file);
  edit(f.manifest);
  writeStateFile(to, f, true);
}

TEST_F(RenderShard, MergeRefusesWhatDoesNotBelongTogether) {
  const std::vector<fs::path> two = shards(render(), 2, dir_ / "two");
  const std::vector<fs::path> three = shards(render(), 3, dir_ / "three");
  expectFailure("merge" + joined({two[0], secondOfTwo(render(" --seed 5"), dir_ / "seed")}) + outArg(), 3,
                "seed (1 vs 5)");
  expectFailure("merge" + joined({two[0], secondOfTwo(render(" --effect defocus=off"), dir_ / "effects")}) + outArg(),
                3, "effects");
  expectFailure("merge" + joined({two[0], secondOfTwo(render(" --domain light=jitter"), dir_ / "domain")}) + outArg(),
                3, "domains");
  expectFailure("merge" + joined({two[0], secondOfTwo(render(" --no-reference"), dir_ / "noref")}) + outArg(), 3,
                "reference_spp");
  // Another scene of the same name, and another spp (another stem: each run then misses a shard).
  fs::create_directories(dir_ / "other");
  const fs::path other = dir_ / "other" / "tiny.toml";
  fs::copy_file(write("other.toml", kScene + "[[sphere]]\ncenter = [1, 0, 0]\nradius = 0.2\n"), other);
  const std::string otherScene = "render " + quoted(other) + " -s sobol.owen --spp 7 --reference-spp 8";
  expectFailure("merge" + joined({two[0], secondOfTwo(otherScene, dir_ / "scene")}) + outArg(), 3, "scene");
  const fs::path spp = secondOfTwo("render " + quoted(scene_) + " -s sobol.owen --spp 8 --reference-spp 8",
                                   dir_ / "spp", "tiny-sobol.owen-8spp");
  expectFailure("merge" + joined({two[0], spp}) + outArg(), 3, "missing shard");
  const fs::path commit = dir_ / "commit.state";
  editManifest(
      two[1], [](nlohmann::json& j) { j["tool"]["commit"] = "0123456"; }, commit);
  expectFailure("merge" + joined({two[0], commit}) + outArg(), 3, "commit");
  expectFailure("merge" + joined({two[0]}) + outArg(), 3, "missing shard(s) 1 of 2");
  fs::copy_file(two[1], dir_ / "copy.state");
  expectFailure("merge" + joined({two[0], two[1], dir_ / "copy.state"}) + outArg(), 3, "duplicates shard 1/2");
  expectFailure("merge" + joined({two[0], three[1], three[2]}) + outArg(), 3, "different splits");
  const fs::path range = dir_ / "range.state";
  editManifest(
      two[1], [](nlohmann::json& j) { j["shard"]["first"] = 2; }, range);
  expectFailure("merge" + joined({two[0], range}) + outArg(), 3, "shard 1/2 of 7 realizations is [3, 7)");
  const fs::path size = dir_ / "size.state";
  editManifest(
      two[1], [](nlohmann::json& j) { j["config"]["width"] = 9; }, size);
  expectFailure("merge" + joined({size}) + outArg(), 3, "a 9×6 image has");
  // Truncated, and one byte of the payload flipped.
  const std::string bytes = readAll(two[1]);
  const fs::path truncated = write("truncated.state", bytes.substr(0, bytes.size() - 9));
  expectFailure("merge" + joined({two[0], truncated}) + outArg(), 3, "truncated state file");
  std::string flipped = bytes;
  flipped[flipped.size() - 20] = char(flipped[flipped.size() - 20] ^ 0x10);
  expectFailure("merge" + joined({two[0], write("corrupt.state", flipped)}) + outArg(), 3, "checksum mismatch");
  expectFailure("merge --keep-state" + joined(two) + outArg(), 2, "is a render");
  // The scene file changed after the shards rendered it.
  write("tiny.toml", kScene + "# edited\n");
  expectFailure("merge" + joined(two) + outArg(), 3, "the scene file changed since its shards rendered it");
}

TEST_F(RenderShard, ShardOptionsAreCheckedBeforeRendering) {
  expectFailure(render(" --shard 3/3") + outArg(), 2, "--shard");
  expectFailure(render(" --shard 0/8") + outArg(), 2, "8 shards of 7 estimates per pixel would leave some empty");
  expectFailure(render(" --shard 0/2 --split 5") + outArg(), 2, "--split 5: needs 1 to 3 parts");
  expectFailure("run " + quoted(scene_) + " --shard 0/2 --keep-state" + outArg(), 2,
                "--keep-state applies to spectrum lists (scene files take all but --keep-state)");
  // `run` takes a scene's shards as render does.
  const Outcome r = run("run " + quoted(scene_) + " --shard 1/2" + outArg());
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(fs::exists(out_ / "tiny-jitter-16spp.shard-1-of-2.state")) << r.out;
}

}  // namespace
}  // namespace stochspec
