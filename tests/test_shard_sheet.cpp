// `render SHEET --shard` and `merge`, end to end through the binary on lavapipe (docs/shards.md, "Render sheet
// shards"): a sheet's shard holds its part of every render's and of the reference's estimates, merge folds them
// and writes bitwise what `render SHEET --split n` writes (every image, the reference and the MSEs of the tables);
// against a plain `render SHEET` each image is within one fp32 step; merge refuses incomplete or mixed sets. A sheet
// (and a sheet's shard) killed with SIGKILL after its checkpoint resumes to bitwise the uninterrupted one, and a
// checkpoint of an edited sheet file is refused.
#include <algorithm>
#include <cmath>
#include <regex>

#include "io/image_files.h"
#include "shard/state_file.h"
#include "shard_harness.h"
#include "test_scene.h"

namespace stochspec {
namespace {

// 8×6 pixels, antialiasing its only effect: a sheet measures each effect's cost with a pipeline of its own, each
// about 2 s to compile on lavapipe, and the shards and merges do not depend on the effects (the scene shards'
// tests have them all on, tests/test_shard_render.cpp).
const std::string kScene = sceneToml({"tiny", 8, 6});

// 3 and 7 estimates per pixel (uneven for n = 2 and 3), a 16 spp reference.
const std::string kSheet = R"([sheet]
scene = "tiny.toml"
strategies = ["random", "sobol.owen"]
spp = [3, 7]
reference_spp = 16
)";

const std::vector<std::string> kRenders = {"random-3spp", "sobol.owen-3spp", "random-7spp", "sobol.owen-7spp"};

class SheetShard : public ShardCliTest {
 protected:
  SheetShard() : ShardCliTest("sheet") {}
  void SetUp() override {
    ShardCliTest::SetUp();
    write("tiny.toml", kScene);
    sheet_ = write("sheet.toml", kSheet);
  }
  std::string render(const std::string& more = "") const { return "render " + quoted(sheet_) + more; }
  // Where `render SHEET --out dir` puts the sheet: dir/<device>/sheet.
  static fs::path sheetDir(const fs::path& dir) {
    for (const auto& e : fs::directory_iterator(dir))
      if (e.is_directory()) return e.path() / "sheet";
    return dir;
  }
  static nlohmann::json summary(const fs::path& sheet) {
    return nlohmann::json::parse(readAll(sheet / "summary.json"));
  }
  // The table's rows without their render times: strategy, spp and MSE.
  static std::vector<std::string> mseRows(const fs::path& sheet) {
    std::vector<std::string> rows;
    const std::string table = readAll(sheet / "table.md");
    static const std::regex row(R"(\| ([^|]+) \| (\d+) \| [0-9.]+ \| ([0-9.e+-]+) \|)");
    for (auto it = std::sregex_iterator(table.begin(), table.end(), row); it != std::sregex_iterator(); ++it)
      rows.push_back((*it)[1].str() + " " + (*it)[2].str() + " " + (*it)[3].str());
    return rows;
  }
  fs::path sheet_;
};

bool sameBytes(const fs::path& a, const fs::path& b) { return readAll(a) == readAll(b) && !readAll(a).empty(); }

TEST_F(SheetShard, MergedShardsAreBitwiseTheSplitSheetAndWithinOneFp32StepOfThePlainOne) {
  const Outcome p = run(render(" --no-plot --out " + quoted(dir_ / "plain")));
  ASSERT_EQ(p.code, 0) << p.err;
  const fs::path plain = sheetDir(dir_ / "plain");
  for (int n : {1, 2, 3}) {
    SCOPED_TRACE("n = " + std::to_string(n));
    const std::string tag = std::to_string(n);
    std::vector<fs::path> files = shards(render(), n, dir_ / ("shards" + tag));
    const Outcome s = run(render(" --no-plot --split " + tag + " --out " + quoted(dir_ / ("split" + tag))));
    ASSERT_EQ(s.code, 0) << s.err;
    const fs::path split = sheetDir(dir_ / ("split" + tag));
    std::reverse(files.begin(), files.end());  // the order they are named in does not matter
    const Outcome r = run("merge --no-plot" + joined(files) + outArg(tag));
    ASSERT_EQ(r.code, 0) << r.err;
    const fs::path merged = out_ / tag / "sheet";
    for (const std::string& stem : kRenders) {
      SCOPED_TRACE(stem);
      for (const char* ext : {".exr", ".png", ".npy"})
        EXPECT_TRUE(sameBytes(merged / "renders" / (stem + ext), split / "renders" / (stem + ext))) << ext;
      const auto manifest = nlohmann::json::parse(readAll(merged / "renders" / (stem + ".json")));
      EXPECT_EQ(manifest["shards"].size(), std::size_t(n));
      EXPECT_FALSE(manifest.contains("device"));
      EXPECT_TRUE(manifest["check"]["passed"].get<bool>());
      // Against the plain sheet: the fp64 means differ by the folds' rounding, the images by one fp32 step at most.
      const Image a = readImageExr(merged / "renders" / (stem + ".exr")),
                  b = readImageExr(plain / "renders" / (stem + ".exr"));
      ASSERT_EQ(a.rgb.size(), b.rgb.size());
      for (std::size_t i = 0; i < a.rgb.size(); ++i)
        EXPECT_LE(std::abs(a.rgb[i] - b.rgb[i]), std::ldexp(std::abs(b.rgb[i]), -23)) << i;
    }
    // The reference too, in the folder its cache key names (whole for n = 1, in n parts otherwise).
    EXPECT_TRUE(sameBytes(merged / "renders" / "reference.npy", split / "renders" / "reference.npy"));
    ASSERT_EQ(fs::exists(split / "renders" / "reference"), true);
    for (const auto& e : fs::directory_iterator(split / "renders" / "reference"))
      EXPECT_TRUE(sameBytes(e.path(), merged / "renders" / "reference" / e.path().filename())) << e.path();
    EXPECT_EQ(mseRows(merged), mseRows(split));
    EXPECT_EQ(mseRows(merged).size(), kRenders.size());
    const nlohmann::json m = summary(merged), sp = summary(split);
    EXPECT_FALSE(m.contains("device"));
    EXPECT_TRUE(m["checks_passed"].get<bool>());
    ASSERT_EQ(m["renders"].size(), sp["renders"].size());
    for (std::size_t k = 0; k < m["renders"].size(); ++k) EXPECT_EQ(m["renders"][k]["mse"], sp["renders"][k]["mse"]);
    EXPECT_EQ(m["sampling"], sp["sampling"]);
    EXPECT_EQ(m["effect_costs"]["effects"].size(), sp["effect_costs"]["effects"].size());
    if (n == 1) {
      EXPECT_TRUE(sameBytes(merged / "renders" / "reference.npy", plain / "renders" / "reference.npy"));
    }
  }
}

// A sheet's shard is one version 2 state file of payload welford-sheet: the reference's and every render's part.
TEST_F(SheetShard, AShardHoldsItsPartOfEveryRender) {
  const StateFile s = readStateFile(shards(render(), 2, dir_ / "two")[1]);
  EXPECT_EQ(s.payload, kWelfordSheet);
  EXPECT_EQ(s.manifest["kind"], "shard");
  EXPECT_EQ(s.manifest["shard"]["first"].get<int>(), 8);  // the reference's estimates [8, 16)
  EXPECT_EQ(s.manifest["shard"]["realizations"].get<int>(), 8);
  ASSERT_EQ(s.manifest["renders"].size(), 4u);
  EXPECT_EQ(s.manifest["renders"][0]["first"].get<int>(), 1);         // [1, 3) of 3
  EXPECT_EQ(s.manifest["renders"][3]["realizations"].get<int>(), 4);  // [3, 7) of 7
  EXPECT_EQ(s.pixels.size(), 5u * 6 * 8 * 6);
  EXPECT_TRUE(s.manifest["check"]["passed"].get<bool>());
}

TEST_F(SheetShard, MergeRefusesIncompleteOrMixedSets) {
  const std::vector<fs::path> three = shards(render(), 3, dir_ / "three");
  const std::vector<fs::path> two = shards(render(), 2, dir_ / "two");
  expectFailure("merge" + joined({three[0], three[2]}) + outArg(), 3, "missing shard(s) 1 of 3");
  expectFailure("merge" + joined({three[0], three[1], two[1]}) + outArg(), 3, "different splits");
  // A sheet of the same name in another folder, with another seed.
  fs::create_directories(dir_ / "other");
  fs::copy_file(dir_ / "tiny.toml", dir_ / "other" / "tiny.toml");
  const fs::path other = dir_ / "other" / "sheet.toml";
  fs::copy_file(write("other.toml", kSheet + "seed = 2\n"), other);
  const Outcome r = run("render " + quoted(other) + " --shard 2/3 --out " + quoted(dir_ / "othershard"));
  ASSERT_EQ(r.code, 0) << r.err;
  expectFailure("merge" + joined({three[0], three[1], dir_ / "othershard" / "sheet.shard-2-of-3.state"}) + outArg(), 3,
                "configuration differs");
  expectFailure("merge --keep-state" + joined(three) + outArg(), 2, "is a render sheet");
  // The sheet file changed after its shards rendered it.
  write("sheet.toml", kSheet + "# edited\n");
  expectFailure("merge --no-plot" + joined(three) + outArg(), 3, "the sheet file changed since its shards rendered it");
}

TEST_F(SheetShard, ShardOptionsAreCheckedBeforeRendering) {
  expectFailure(render(" --shard 0/4") + outArg(), 2, "its fewest estimates per pixel: 3");
  expectFailure(render(" --split 4") + outArg(), 2, "--split 4: needs 1 to 3 parts");
  expectFailure(render(" --shard 0/2 --split 2") + outArg(), 2, "--split 2: needs 1 to 1 parts");
  expectFailure(render(" --split 2 --resume") + outArg(), 2, "--resume: only a render sheet in one part checkpoints");
  expectFailure("run " + quoted(sheet_) + " --shard 0/2 --keep-state" + outArg(), 2,
                "render sheets take all but --keep-state");
  // `run` takes a sheet's shards as render does; --resume (the Slurm task's) with no checkpoint starts over, with a
  // note.
  const Outcome r = run("run " + quoted(sheet_) + " --shard 1/2 --resume" + outArg());
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(fs::exists(out_ / "sheet.shard-1-of-2.state")) << r.out;
  EXPECT_NE(r.err.find("no checkpoint, starting from the first estimate"), std::string::npos) << r.err;
}

TEST_F(SheetShard, AKilledSheetResumesToTheUninterruptedOne) {
  // 130 rows, three bands: checkpoints fall inside a render (after a band) as well as between renders.
  const std::string tall = sceneToml({"tiny", 8, 130});
  write("tiny.toml", tall);
  const fs::path saved = dir_ / "saved.checkpoint.state";
  for (const std::string shard : {"", " --shard 1/2"}) {
    SCOPED_TRACE(shard.empty() ? "sheet" : "shard");
    const std::string stem = shard.empty() ? "sheet" : "sheet.shard-1-of-2";
    const fs::path whole = dir_ / ("whole" + stem), resumed = dir_ / ("resumed" + stem);
    const Outcome w = run(render(shard + " --no-plot --checkpoint-seconds 0 --out " + quoted(whole)));
    ASSERT_EQ(w.code, 0) << w.err;
    const fs::path checkpoint = resumed / (stem + ".checkpoint.state");
    ASSERT_TRUE(
        killOnceWritten(render(shard + " --no-plot --checkpoint-seconds 0.01 --out " + quoted(resumed)), checkpoint))
        << "no checkpoint appeared";
    const StateFile c = readStateFile(checkpoint);
    EXPECT_EQ(c.payload, kWelfordSheet);
    EXPECT_EQ(c.manifest["kind"], "checkpoint");
    const int parts = c.manifest["done"]["parts"];
    EXPECT_LT(parts, 5) << "the reference and four renders";
    // A plain sheet's reference is in its cache, not in the checkpoint.
    const int held = shard.empty() ? std::max(0, parts - 1) : parts;
    EXPECT_EQ(c.pixels.size(), std::size_t(held + 1) * 6 * 8 * 130);
    EXPECT_FALSE(fs::exists(shard.empty() ? sheetDir(resumed) / "summary.json" : resumed / (stem + ".state")));
    if (shard.empty()) fs::copy_file(checkpoint, saved);
    const Outcome r = run(render(shard + " --no-plot --resume --out " + quoted(resumed)));
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_NE(r.err.find("resuming after " + std::to_string(parts) + " of 5 parts"), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(checkpoint)) << "a finished sheet leaves no checkpoint";
    if (shard.empty()) {
      const fs::path a = sheetDir(resumed), b = sheetDir(whole);
      for (const std::string& name : kRenders)
        for (const char* ext : {".exr", ".png", ".npy"})
          EXPECT_TRUE(sameBytes(a / "renders" / (name + ext), b / "renders" / (name + ext))) << name << ext;
      EXPECT_TRUE(sameBytes(a / "renders" / "reference.npy", b / "renders" / "reference.npy"));
      EXPECT_EQ(mseRows(a), mseRows(b));
      EXPECT_EQ(mseRows(a).size(), kRenders.size());
    } else {
      const StateFile a = readStateFile(resumed / (stem + ".state")), b = readStateFile(whole / (stem + ".state"));
      EXPECT_EQ(a.pixels, b.pixels);
      EXPECT_EQ(a.manifest["renders"], b.manifest["renders"]);
      EXPECT_EQ(a.manifest["reference"], b.manifest["reference"]);
      EXPECT_FALSE(a.pixels.empty());
    }
  }
  // The sheet file changed since the checkpoint was written: refused, nothing written beside it.
  write("sheet.toml", kSheet + "# edited\n");
  fs::create_directories(out_);
  fs::copy_file(saved, out_ / "sheet.checkpoint.state");
  const Outcome r = run(render(" --no-plot --resume") + outArg());
  EXPECT_EQ(r.code, 3) << r.err;
  EXPECT_NE(r.err.find("the checkpoint is of another run (config: sheet_fnv1a"), std::string::npos) << r.err;
  EXPECT_EQ(outputFiles(), 1u);
}

}  // namespace
}  // namespace stochspec
