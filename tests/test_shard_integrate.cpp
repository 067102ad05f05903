// `integrate --shard` and `merge`, end to end through the binary on lavapipe (docs/shards.md): a shard holds the
// secondary estimates of its realizations, merge concatenates them, so merged shards write bitwise the CSV of the
// `--split n` run and of the plain run (no rounding at all: the same estimates); merge refuses what does not belong
// together and writes nothing.
#include <algorithm>
#include <cstring>
#include <functional>

#include "shard/state_file.h"
#include "shard_harness.h"

namespace stochspec {
namespace {

// instances × M = 3 × 5 = 15 realizations per (sampler, N): uneven for n = 2 and 7, and shard ranges that cross
// instances.
std::string adHoc(int seed = 2, int m = 5) {
  return "integrate -s jitter,gjitter:0.25 --integrand II -n 4 9 16 -m " + std::to_string(m) +
         " --instances 3 --seed " + std::to_string(seed);
}
const std::string kRun = adHoc();

// A file's lines without its provenance (comment lines of a CSV; the device and command lines of the Markdown).
std::string data(const fs::path& file) {
  std::istringstream in(readAll(file));
  std::string line, kept;
  while (std::getline(in, line))
    if (line.rfind('#', 0) != 0 || file.extension() == ".md")
      if (line.rfind("Device: ", 0) != 0 && line.rfind("Produced by ", 0) != 0) kept += line + "\n";
  return kept;
}

class IntegrateShard : public ShardCliTest {
 protected:
  IntegrateShard() : ShardCliTest("integrate") {}

  void runInto(const std::string& args, const fs::path& dir) const {
    const Outcome r = run(args + " --out " + quoted(dir));
    ASSERT_EQ(r.code, 0) << r.err;
  }

  // Every file of `names` in `dir` has the data of the same file in `reference`.
  static void expectSameData(const fs::path& dir, const fs::path& reference, const std::vector<std::string>& names) {
    for (const std::string& name : names) {
      SCOPED_TRACE(name);
      ASSERT_TRUE(fs::exists(dir / name));
      EXPECT_EQ(data(dir / name), data(reference / name));
      EXPECT_GT(data(dir / name).size(), 100u);
    }
  }
};

TEST_F(IntegrateShard, MergedShardsAreBitwiseTheSplitRunAndThePlainRun) {
  runInto(kRun, dir_ / "plain");
  const std::vector<std::string> outputs = {"integrate.csv", "convergence.csv", "convergence.md"};
  for (int n : {1, 2, 3, 7}) {
    SCOPED_TRACE("n = " + std::to_string(n));
    const std::string tag = std::to_string(n);
    std::vector<fs::path> files = shards(kRun, n, dir_ / ("shards" + tag));
    // A shard is a version 2 state file of its estimates: 6 (sampler, N) × 1 integrand × its realizations.
    const StateFile last = readStateFile(files.back());
    EXPECT_EQ(last.payload, kEstimates);
    EXPECT_EQ(last.manifest["shard"]["realizations"].get<int>(), 15 - 15 * (n - 1) / n);
    EXPECT_EQ(last.estimates.size(), 6u * last.manifest["shard"]["realizations"].get<std::size_t>());
    runInto(kRun + " --split " + tag, dir_ / ("split" + tag));
    std::reverse(files.begin(), files.end());  // the order they are named in does not matter
    const Outcome r = run("merge" + joined(files) + outArg(tag));
    ASSERT_EQ(r.code, 0) << r.err;
    expectSameData(out_ / tag, dir_ / ("split" + tag), outputs);
    expectSameData(out_ / tag, dir_ / "plain", outputs);
    const auto manifest = nlohmann::json::parse(readAll(out_ / tag / "integrate.json"));
    EXPECT_EQ(manifest["shards"].size(), std::size_t(n));
    EXPECT_EQ(manifest["layout"]["parts"].get<int>(), n);
    EXPECT_FALSE(manifest.contains("device"));
  }
}

// The hypotheses (Figure 6's disagreements): which variants the report fits depends on the baseline's slopes, so
// every shard estimates all of them; the merge reports as the run.
TEST_F(IntegrateShard, AHypothesesExperimentShardsAndMerges) {
  const fs::path toml = write("small.toml", R"(name = "small"
kind = "hypotheses"
strategies = ["jitter", "gjitter:0.25"]
integrands = ["II"]
n = [4, 16, 64]
realizations = 4
instances = 2
seed = 3
hypothesis = [
  {name = "fewer-instances", instances = 1, weighted = false},
  {name = "sigma-per-n", strategies = ["gjitter:0.25"], modifier = "n"},
]
)");
  runInto("integrate " + quoted(toml.string()), dir_ / "plain");
  // `run FILE --shard` hands the file to integrate with the same sharding.
  const std::vector<fs::path> files = shards("run " + quoted(toml.string()), 3, dir_ / "shards", "small");
  EXPECT_EQ(readStateFile(files[0]).manifest["estimates"].size(), 9u);  // 2 strategies × 3 N, and the variant's 3
  const Outcome r = run("merge" + joined(files) + outArg());
  ASSERT_EQ(r.code, 0) << r.err;
  expectSameData(out_, dir_ / "plain", {"hypotheses.csv", "hypotheses.md", "convergence.csv", "convergence.md"});
}

// Figure 10's sweep: the CSV and the EXR (no provenance in it) byte for byte, and its plot.
TEST_F(IntegrateShard, AFig10SweepShardsAndMerges) {
  const fs::path toml = write("sweep.toml", R"(name = "sweep"
kind = "fig10"
n = [16]
realizations = 3
instances = 2
betas = [0.0, 0.5]
sigmas = [0.0, 0.25]

[plot]
script = "plot_integrate"
title = "sweep"
)");
  const std::string args = "integrate " + quoted(toml.string());
  runInto(args + " --no-plot", dir_ / "plain");
  const std::vector<fs::path> files = shards(args, 2, dir_ / "shards", "sweep");
  const Outcome r = run("merge" + joined(files) + outArg());
  ASSERT_EQ(r.code, 0) << r.err;
  expectSameData(out_, dir_ / "plain", {"sweep.csv"});
  EXPECT_EQ(readAll(out_ / "sweep.exr"), readAll(dir_ / "plain" / "sweep.exr"));
  // The shards name the suite's plot script, so the merge plots as the run would; --no-plot skips it.
  EXPECT_TRUE(fs::exists(out_ / "sweep.png")) << r.err;
  const Outcome quiet = run("merge" + joined(files) + " --no-plot" + outArg("quiet"));
  ASSERT_EQ(quiet.code, 0) << quiet.err;
  EXPECT_FALSE(fs::exists(out_ / "quiet" / "sweep.png"));
  EXPECT_TRUE(fs::exists(out_ / "quiet" / "sweep.exr"));
}

// Version 2 byte for byte as docs/shards.md lays it out, and read back; version 1 keeps its own layout.
TEST_F(IntegrateShard, StateFileVersion2HasTheDocumentedLayout) {
  StateFile file;
  file.payload = kEstimates;
  file.manifest = {{"kind", "shard"}};
  file.estimates = {0.25, -1.5, 3e-300};
  writeStateFile(dir_ / "v2.state", file, true);
  const std::string bytes = readAll(dir_ / "v2.state");
  auto u32 = [&](std::size_t at) {
    std::uint32_t v;
    std::memcpy(&v, bytes.data() + at, 4);
    return v;
  };
  auto u64 = [&](std::size_t at) {
    std::uint64_t v;
    std::memcpy(&v, bytes.data() + at, 8);
    return v;
  };
  const std::string manifest = file.manifest.dump();
  ASSERT_EQ(bytes.size(), 56 + manifest.size() + 24 + 4);
  EXPECT_EQ(bytes.substr(0, 16), "STOCHSPEC-STATE\n");
  EXPECT_EQ(u32(16), 2u);
  EXPECT_EQ(bytes.substr(20, 16), std::string("estimates\0\0\0\0\0\0\0", 16));
  EXPECT_EQ(u32(36), 0u);
  EXPECT_EQ(u64(40), manifest.size());
  EXPECT_EQ(u64(48), 24u);
  EXPECT_EQ(bytes.substr(56, manifest.size()), manifest);
  EXPECT_EQ(std::memcmp(bytes.data() + 56 + manifest.size(), file.estimates.data(), 24), 0);
  EXPECT_EQ(u32(bytes.size() - 4), crc32Of(0, bytes.data(), bytes.size() - 4));
  const StateFile back = readStateFile(dir_ / "v2.state");
  EXPECT_EQ(back.payload, kEstimates);
  EXPECT_EQ(back.values, 3u);
  EXPECT_EQ(back.estimates, file.estimates);
  EXPECT_EQ(back.manifest, file.manifest);
  // Version 1 (a spectrum's Welford grid): K at 20 and the count at 24, as before.
  StateFile grid{file.manifest, {2, 5, std::vector<double>(4 * Accumulator::elements(2), 0.5)}};
  writeStateFile(dir_ / "v1.state", grid, true);
  const std::string v1 = readAll(dir_ / "v1.state");
  std::uint32_t version = 0, k = 0;
  std::memcpy(&version, v1.data() + 16, 4);
  std::memcpy(&k, v1.data() + 20, 4);
  EXPECT_EQ(version, 1u);
  EXPECT_EQ(k, 2u);
  EXPECT_EQ(v1.size(), 40 + manifest.size() + 32 * Accumulator::elements(2) + 4);
  EXPECT_EQ(readStateFile(dir_ / "v1.state").payload, kWelfordGrid);
}

// Rewrites a shard's manifest (with a valid checksum): what a shard of another run would say.
void editManifest(const fs::path& file, const std::function<void(nlohmann::json&)>& edit, const fs::path& to) {
  StateFile f = readStateFile(file);
  edit(f.manifest);
  writeStateFile(to, f, true);
}

TEST_F(IntegrateShard, MergeRefusesWhatDoesNotBelongTogether) {
  const std::vector<fs::path> two = shards(kRun, 2, dir_ / "two");
  const std::vector<fs::path> three = shards(kRun, 3, dir_ / "three");
  const fs::path seed = shards(adHoc(3), 2, dir_ / "seed")[1];
  expectFailure("merge" + joined({two[0], seed}) + outArg(), 3, "seed (2 vs 3)");
  const fs::path m = shards(adHoc(2, 6), 2, dir_ / "m")[1];
  expectFailure("merge" + joined({two[0], m}) + outArg(), 3, "configuration differs");
  const fs::path commit = dir_ / "commit.state", blocks = dir_ / "blocks.state", kind = dir_ / "kind.state";
  editManifest(
      two[1], [](nlohmann::json& j) { j["tool"]["commit"] = "0123456"; }, commit);
  expectFailure("merge" + joined({two[0], commit}) + outArg(), 3, "commit");
  // The blocks a shard says it holds must be the ones its configuration needs, in order.
  auto swapBlocks = [](nlohmann::json& j) { std::swap(j["estimates"][0], j["estimates"][1]); };
  const fs::path swapped0 = dir_ / "swapped0.state", swapped1 = dir_ / "swapped1.state";
  editManifest(two[1], swapBlocks, blocks);
  expectFailure("merge" + joined({two[0], blocks}) + outArg(), 3, "estimates of other (sampler, N)");
  editManifest(two[0], swapBlocks, swapped0);
  editManifest(two[1], swapBlocks, swapped1);
  expectFailure("merge" + joined({swapped0, swapped1}) + outArg(), 3, "configuration needs");
  editManifest(
      two[1], [](nlohmann::json& j) { j["config"]["kind"] = "fig11"; }, kind);
  expectFailure("merge" + joined({kind}) + outArg(), 3, "config.kind");
  // A spectrum shard under the same stem is not part of the run.
  const Outcome spectrum = run("spectrum -s jitter -n 16 -m 4 -r 16 --shard 1/2 --out " + quoted(dir_ / "spectrum"));
  ASSERT_EQ(spectrum.code, 0) << spectrum.err;
  const fs::path forged = dir_ / "forged.state";
  editManifest(
      dir_ / "spectrum" / "jitter.shard-1-of-2.state", [](nlohmann::json& j) { j["stem"] = "integrate"; }, forged);
  expectFailure("merge" + joined({two[0], forged}) + outArg(), 3, "not one run");
  expectFailure("merge" + joined({two[0]}) + outArg(), 3, "missing shard(s) 1 of 2");
  fs::copy_file(two[0], dir_ / "copy.state");
  expectFailure("merge" + joined({two[0], two[1], dir_ / "copy.state"}) + outArg(), 3, "duplicates shard 0/2");
  expectFailure("merge" + joined({two[0], three[1], three[2]}) + outArg(), 3, "overlaps");
  const std::string bytes = readAll(two[1]);
  const fs::path truncated = write("truncated.state", bytes.substr(0, bytes.size() - 9));
  expectFailure("merge" + joined({two[0], truncated}) + outArg(), 3, "truncated");
  expectFailure("merge" + joined({two[0], write("long.state", bytes + "x")}) + outArg(), 3, "too long");
  std::string flipped = bytes;
  flipped[bytes.size() - 20] ^= 1;  // inside the estimates
  expectFailure("merge" + joined({two[0], write("corrupt.state", flipped)}) + outArg(), 3, "checksum mismatch");
  std::string otherKind = bytes;
  otherKind[20] = 'E';  // the payload kind, "estimates" → "Estimates"
  expectFailure("merge" + joined({two[0], write("kind2.state", otherKind)}) + outArg(), 3, "unknown payload kind");
  expectFailure("merge" + joined(two) + " --keep-state" + outArg(), 2, "--keep-state");
  // And the pieces that do belong together still merge.
  const Outcome ok = run("merge" + joined(two) + outArg());
  EXPECT_EQ(ok.code, 0) << ok.err;
}

// The estimates of a shard state file or checkpoint.
std::vector<double> estimatesOf(const fs::path& file) { return readStateFile(file).estimates; }

// --predict: the prediction's M realizations of each (sampler, N) split by the same rule (M = 7: parts 3, 4 and
// 2, 2, 3), so merged shards write bitwise the prediction of the plain run and of the --split n run.
const std::string kPredict = "integrate -s jitter,random --integrand trig -n 16 64 -m 7 --instances 2 --predict";

TEST_F(IntegrateShard, PredictionShardsMergeBitwise) {
  runInto(kPredict, dir_ / "plain");
  const std::vector<std::string> outputs = {"prediction.csv", "prediction.md", "integrate.csv"};
  for (int n : {1, 2, 3}) {
    SCOPED_TRACE("n = " + std::to_string(n));
    const std::string tag = std::to_string(n);
    const std::vector<fs::path> files = shards(kPredict, n, dir_ / ("shards" + tag));
    const nlohmann::json prediction = readStateFile(files.back()).manifest["prediction"];
    EXPECT_EQ(prediction["realizations"].get<int>(), 7 - 7 * (n - 1) / n);
    EXPECT_EQ(prediction["blocks"].size(), 4u);
    runInto(kPredict + " --split " + tag, dir_ / ("split" + tag));
    const Outcome r = run("merge" + joined(files) + outArg(tag));
    ASSERT_EQ(r.code, 0) << r.err;
    expectSameData(out_ / tag, dir_ / ("split" + tag), outputs);
    expectSameData(out_ / tag, dir_ / "plain", outputs);
    const auto manifest = nlohmann::json::parse(readAll(out_ / tag / "integrate.json"));
    EXPECT_EQ(manifest["outputs"]["prediction_csv"], "prediction.csv");
  }
}

TEST_F(IntegrateShard, MergeRefusesPredictionShardsThatDoNotBelongTogether) {
  const std::vector<fs::path> two = shards(kPredict, 2, dir_ / "two");
  // Shards of the same run without --predict.
  const std::string plain = kPredict.substr(0, kPredict.size() - std::string(" --predict").size());
  const std::vector<fs::path> without = shards(plain, 2, dir_ / "without");
  expectFailure("merge" + joined({two[0], without[1]}) + outArg(), 3, "predict (true vs false)");
  // A shard that says --predict but carries no prediction (its estimates alone, a consistent file).
  StateFile f = readStateFile(two[1]);
  f.manifest.erase("prediction");
  f.estimates.resize(4 * f.manifest["shard"]["realizations"].get<std::size_t>());
  writeStateFile(dir_ / "bare.state", f, true);
  expectFailure("merge" + joined({two[0], dir_ / "bare.state"}) + outArg(), 3,
                "holds no prediction, which its configuration asks for");
  // Or the prediction of another part of M.
  StateFile moved = readStateFile(two[1]);
  moved.manifest["prediction"]["first"] = 2;
  writeStateFile(dir_ / "moved.state", moved, true);
  expectFailure("merge" + joined({two[0], dir_ / "moved.state"}) + outArg(), 3, "holds the prediction's realizations");
  const Outcome ok = run("merge" + joined(two) + outArg());
  EXPECT_EQ(ok.code, 0) << ok.err;
}

// Killed with SIGKILL after a checkpoint, a run (and a shard) resumes to the uninterrupted run's estimates: 192
// realizations of N = 16384 (3 submissions of 2^20 points), checkpoints every 0.1 s.
TEST_F(IntegrateShard, AKilledRunResumesToTheUninterruptedResult) {
  const std::string args = "integrate -s jitter --integrand II -n 16384 --instances 4 --seed 7";
  for (const std::string shard : {"", " --shard 1/3"}) {
    SCOPED_TRACE(shard.empty() ? "run" : "shard");
    const std::string stem = shard.empty() ? "integrate" : "integrate.shard-1-of-3";
    const std::string run_ = args + (shard.empty() ? " -m 48" : " -m 144") + shard;  // 192 realizations either way
    const fs::path whole = dir_ / ("whole" + stem), resumed = dir_ / ("resumed" + stem);
    runInto(run_ + " --checkpoint-seconds 0", whole);
    const fs::path checkpoint = resumed / (stem + ".checkpoint.state");
    ASSERT_TRUE(killOnceWritten(run_ + " --checkpoint-seconds 0.1 --out " + quoted(resumed), checkpoint))
        << "no checkpoint appeared";
    const StateFile saved = readStateFile(checkpoint);
    EXPECT_EQ(saved.manifest["kind"], "checkpoint");
    const std::size_t done = saved.estimates.size();
    EXPECT_GT(done, 0u);
    EXPECT_LT(done, 192u) << "the run finished before it was killed: nothing was resumed";
    EXPECT_FALSE(fs::exists(resumed / "integrate.csv"));
    const Outcome r = run(run_ + " --checkpoint-seconds 0.1 --resume --out " + quoted(resumed));
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_NE(r.err.find("resuming after " + std::to_string(done) + " realizations"), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(checkpoint)) << "a finished run leaves no checkpoint";
    if (shard.empty()) {
      expectSameData(resumed, whole, {"integrate.csv"});
    } else {
      EXPECT_EQ(estimatesOf(resumed / (stem + ".state")), estimatesOf(whole / (stem + ".state")));
      EXPECT_EQ(estimatesOf(whole / (stem + ".state")).size(), 192u);
    }
  }
}

// A checkpoint is refused (exit 3, nothing written) unless it is this run's at this commit and its estimates fit;
// one that holds every estimate already finishes the run without the device estimating anything.
TEST_F(IntegrateShard, ResumeRefusesTheCheckpointOfAnotherRun) {
  // A whole run's estimates as a checkpoint: shard 0/1 of it, with the realizations of each (sampler, N).
  auto checkpointOf = [&](const std::string& args, const std::string& tag) {
    StateFile f = readStateFile(shards(args, 1, dir_ / tag)[0]);
    f.manifest["kind"] = "checkpoint";
    for (nlohmann::json& block : f.manifest["estimates"]) block["realizations"] = 15;
    return f;
  };
  const StateFile mine = checkpointOf(kRun, "mine"), other = checkpointOf(adHoc(3), "other");
  const fs::path checkpoint = out_ / "integrate.checkpoint.state";
  auto expectRefused = [&](const StateFile& f, const std::string& why) {
    SCOPED_TRACE(why);
    fs::create_directories(out_);
    writeStateFile(checkpoint, f, true);
    const Outcome r = run(kRun + " --resume" + outArg());
    EXPECT_EQ(r.code, 3) << r.err;
    EXPECT_NE(r.err.find(why), std::string::npos) << r.err;
    EXPECT_EQ(outputFiles(), 1u) << "nothing written beside the refused checkpoint";
    fs::remove_all(out_);
  };
  expectRefused(other, "the checkpoint is of another run (config: seed (3 vs 2)");
  StateFile commit = mine;
  commit.manifest["tool"]["commit"] = "0123456";
  expectRefused(commit, "written by commit \"0123456\"");
  StateFile shard = mine;
  shard.manifest["shard"]["count"] = 2;
  expectRefused(shard, "(shard: count (2 vs 1)");
  StateFile tooMany = mine;
  tooMany.manifest["estimates"][2]["realizations"] = 16;
  expectRefused(tooMany, "do not fit the run");
  StateFile gap = mine;
  gap.manifest["estimates"][0]["realizations"] = 14;  // only the last may be partial
  expectRefused(gap, "do not fit the run");
  StateFile extra = mine;
  extra.estimates.push_back(0.5);
  expectRefused(extra, "more estimates than its manifest lists");
  // No checkpoint: a note, and the run starts from the first realization.
  runInto(kRun, dir_ / "plain");
  const Outcome none = run(kRun + " --resume" + outArg("none"));
  ASSERT_EQ(none.code, 0) << none.err;
  EXPECT_NE(none.err.find("no checkpoint, starting from the first realization"), std::string::npos) << none.err;
  expectSameData(out_ / "none", dir_ / "plain", {"integrate.csv", "convergence.csv"});
  // `run` hands an integration file's --resume and --checkpoint-seconds to integrate.
  const fs::path toml = write("e.toml", "strategies = [\"jitter\"]\nintegrands = [\"I\"]\nn = [4]\n");
  const Outcome file = run("run " + quoted(toml.string()) + " --resume --checkpoint-seconds 0.5" + outArg("file"));
  ASSERT_EQ(file.code, 0) << file.err;
  EXPECT_NE(file.err.find("e.checkpoint.state: no checkpoint"), std::string::npos) << file.err;
  // Every estimate in the checkpoint: the run reports from them alone.
  fs::create_directories(out_ / "all");
  writeStateFile(out_ / "all" / "integrate.checkpoint.state", mine, true);
  const Outcome all = run(kRun + " --resume" + outArg("all"));
  ASSERT_EQ(all.code, 0) << all.err;
  EXPECT_NE(all.err.find("resuming after 90 realizations of 6 (sampler, N)"), std::string::npos) << all.err;
  expectSameData(out_ / "all", dir_ / "plain", {"integrate.csv", "convergence.csv"});
  EXPECT_FALSE(fs::exists(out_ / "all" / "integrate.checkpoint.state"));
}

TEST_F(IntegrateShard, ShardOptionsAreValidatedBeforeAnyWork) {
  expectFailure(kRun + " --shard 2/2" + outArg(), 2, "0 ≤ i < n");
  expectFailure(kRun + " --shard 0/16" + outArg(), 2, "would leave some empty");
  expectFailure(kRun + " --split 16" + outArg(), 2, "would leave some empty");
  const fs::path toml = write("e.toml", "strategies = [\"jitter\"]\nintegrands = [\"I\"]\nn = [4]\n");
  expectFailure("run " + quoted(toml.string()) + " --shard 0/2 --keep-state" + outArg(), 2,
                "integration files take all but --keep-state");
  expectFailure(kRun + " --keep-state" + outArg(), 2, "--keep-state");
  expectFailure(kRun + " --split 2 --resume" + outArg(), 2, "--resume");
}

}  // namespace
}  // namespace stochspec
