// `render --resume` end to end through the binary on lavapipe (docs/shards.md, "Checkpoints and --resume"): a render
// and a render shard killed with SIGKILL after their checkpoint resume to bitwise the uninterrupted image and
// per-pixel state; a checkpoint of another run (another scene file content, seed, commit) is refused, exit 3,
// nothing written.
#include <functional>

#include "shard/state_file.h"
#include "shard_harness.h"
#include "test_scene.h"

namespace stochspec {
namespace {

// 8×256 pixels: four bands of 64 rows, so a checkpoint falls between submissions well before the end; 16
// visibility rays per estimate keep each band long enough on lavapipe for the kill to land mid-render.
const std::string kScene = sceneToml({"tall", 8, 256, 16});

const std::string kStem = "tall-jitter-36spp";

class RenderResume : public ShardCliTest {
 protected:
  RenderResume() : ShardCliTest(kStem) {}
  void SetUp() override {
    ShardCliTest::SetUp();
    scene_ = write("tall.toml", kScene);
  }
  std::string render(const std::string& more = "") const {
    return "render " + quoted(scene_) + " -s jitter --spp 36 --no-reference" + more;
  }
  fs::path scene_;
};

TEST_F(RenderResume, AKilledRenderResumesToTheUninterruptedResult) {
  for (const std::string shard : {"", " --shard 1/3"}) {
    SCOPED_TRACE(shard.empty() ? "render" : "shard");
    const std::string stem = shard.empty() ? kStem : kStem + ".shard-1-of-3";
    const std::string output = shard.empty() ? kStem + ".exr" : stem + ".state";
    const fs::path whole = dir_ / ("whole" + stem), resumed = dir_ / ("resumed" + stem);
    const Outcome w = run(render(shard + " --checkpoint-seconds 0 --out " + quoted(whole)));
    ASSERT_EQ(w.code, 0) << w.err;
    const fs::path checkpoint = resumed / (stem + ".checkpoint.state");
    ASSERT_TRUE(killOnceWritten(render(shard + " --checkpoint-seconds 0.01 --out " + quoted(resumed)), checkpoint))
        << "no checkpoint appeared";
    const StateFile saved = readStateFile(checkpoint);
    EXPECT_EQ(saved.payload, kWelfordImage);
    EXPECT_EQ(saved.manifest["kind"], "checkpoint");
    EXPECT_EQ(saved.manifest["shard"]["realizations"].get<int>(), shard.empty() ? 36 : 12);
    const int rows = saved.manifest["done"]["rows"], estimates = saved.manifest["done"]["estimates"];
    EXPECT_TRUE(rows > 0 || estimates > 0) << "a checkpoint holds some estimates";
    EXPECT_LT(rows, 256) << "the render finished before it was killed: nothing was resumed";
    EXPECT_FALSE(fs::exists(resumed / output));
    const Outcome r = run(render(shard + " --resume --out " + quoted(resumed)));
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_NE(r.err.find("resuming after rows [0, " + std::to_string(rows) + ") whole and " +
                         std::to_string(estimates) + " estimates"),
              std::string::npos)
        << r.err;
    EXPECT_FALSE(fs::exists(checkpoint)) << "a finished render leaves no checkpoint";
    if (shard.empty()) {
      EXPECT_EQ(readAll(resumed / output), readAll(whole / output));
      EXPECT_EQ(readAll(resumed / (kStem + ".png")), readAll(whole / (kStem + ".png")));
    } else {
      EXPECT_EQ(readStateFile(resumed / output).pixels, readStateFile(whole / output).pixels);
    }
    EXPECT_FALSE(readAll(whole / output).empty());
  }
}

// A checkpoint made from shard 0/1 of a run (the plain render's range), with the manifest edited as `edit` says.
void checkpointFrom(const fs::path& shard, const fs::path& to, const std::function<void(nlohmann::json&)>& edit) {
  StateFile f = readStateFile(shard);
  f.manifest["kind"] = "checkpoint";
  f.manifest["done"] = {{"rows", 64}, {"estimates", 5}};
  f.manifest["timings"] = {{"render_ms", 1.0}};
  edit(f.manifest);
  fs::create_directories(to.parent_path());
  writeStateFile(to, f, true);
}

TEST_F(RenderResume, ResumeRefusesTheCheckpointOfAnotherRun) {
  const std::vector<fs::path> one = shards(render(), 1, dir_ / "one");
  auto expectRefused = [&](const std::string& args, const std::function<void(nlohmann::json&)>& edit,
                           const std::string& why, const std::string& stem = kStem) {
    SCOPED_TRACE(why);
    checkpointFrom(one[0], out_ / (stem + ".checkpoint.state"), edit);
    const Outcome r = run(args + " --resume" + outArg());
    EXPECT_EQ(r.code, 3) << r.err;
    EXPECT_NE(r.err.find(why), std::string::npos) << r.err;
    EXPECT_EQ(outputFiles(), 1u) << "nothing written beside the refused checkpoint";
    fs::remove_all(out_);
  };
  auto asIs = [](nlohmann::json&) {};
  expectRefused(render(" --seed 3"), asIs, "the checkpoint is of another run (config: seed (1 vs 3)");
  expectRefused(
      render(), [](nlohmann::json& m) { m["tool"]["commit"] = "0123456"; }, "the checkpoint was written by commit");
  expectRefused(
      render(), [](nlohmann::json& m) { m["done"]["rows"] = 32; }, "is not one the render of 256 rows");
  expectRefused(render(" --shard 0/2"), asIs, "the checkpoint is of another run (shard: count (1 vs 2)",
                kStem + ".shard-0-of-2");
  // The scene file changed since the checkpoint was written.
  write("tall.toml", kScene + "# edited\n");
  expectRefused(render(), asIs, "the checkpoint is of another run (config: scene_fnv1a");
}

TEST_F(RenderResume, ResumeNeedsOnePart) {
  expectFailure(render(" --split 2 --resume") + outArg(), 2, "--resume: only a render in one part checkpoints");
  // With no checkpoint, --resume starts over (with a note), through `run` too (its defaults: jitter, 16 spp).
  const Outcome r = run("run " + quoted(scene_) + " --shard 1/2 --resume" + outArg());
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.err.find("no checkpoint, starting from the first estimate"), std::string::npos) << r.err;
  EXPECT_TRUE(fs::exists(out_ / "tall-jitter-16spp.shard-1-of-2.state"));
}

}  // namespace
}  // namespace stochspec
