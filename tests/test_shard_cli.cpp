// Shards, merges, checkpoints and device lists, end to end through the binary on lavapipe: merged shards are
// bitwise the run with the same layout (--split n) and within 1e-13 of a plain run; merge refuses what does not
// belong together and writes nothing; a run killed with SIGKILL resumes to bitwise the uninterrupted result.
#include <algorithm>
#include <cmath>

#include "io/points_file.h"
#include "shard/state_file.h"
#include "shard_harness.h"

namespace stochspec {
namespace {

// A small run with M = 11, uneven for every n but 1 and 11.
std::string smallRun(int seed = 3, int k = 16) {
  return "spectrum -s jitter -n 16 -m 11 -r " + std::to_string(k) + " --seed " + std::to_string(seed) +
         " --checkpoint-seconds 0";
}
const std::string kRun = smallRun();

class ShardTest : public ShardCliTest {
 protected:
  ShardTest() : ShardCliTest("jitter") {}

  // The whole run's state, written by `args --keep-state` into `dir`.
  Accumulator stateOf(const std::string& args, const fs::path& dir, const std::string& stem = "jitter") const {
    const Outcome r = run(args + " --keep-state --out " + quoted(dir));
    EXPECT_EQ(r.code, 0) << r.err;
    return readStateFile(dir / (stem + ".state")).state;
  }

  Accumulator merged(const std::vector<fs::path>& files, const fs::path& dir,
                     const std::string& stem = "jitter") const {
    const Outcome r = run("merge" + joined(files) + " --keep-state --out " + quoted(dir));
    EXPECT_EQ(r.code, 0) << r.err;
    return readStateFile(dir / (stem + ".state")).state;
  }

  // Shards 0…n−1 of `args`, merged (named in reverse order: it does not matter), against the `--split n` run and
  // the plain run's state `plain`; returns the merged manifest.
  nlohmann::json expectMergeIsTheSplitRun(const std::string& args, int n, const Accumulator& plain,
                                          const std::string& stem = "jitter") const;
};

void expectBitwise(const Accumulator& a, const Accumulator& b) {
  EXPECT_EQ(a.count, b.count);
  ASSERT_EQ(a.values.size(), b.values.size());
  EXPECT_EQ(std::memcmp(a.values.data(), b.values.data(), a.values.size() * sizeof(double)), 0);
}

// max |a − b| / max |b| per quantity (mean.re, mean.im, m2.re, m2.im): relative to the quantity's scale.
double relativeDifference(const Accumulator& a, const Accumulator& b) {
  double worst = 0;
  for (int q = 0; q < 4; ++q) {
    double diff = 0, scale = 0;
    for (std::size_t i = std::size_t(q); i < b.values.size(); i += 4) {
      diff = std::max(diff, std::abs(a.values[i] - b.values[i]));
      scale = std::max(scale, std::abs(b.values[i]));
    }
    worst = std::max(worst, diff / scale);
  }
  return worst;
}

nlohmann::json ShardTest::expectMergeIsTheSplitRun(const std::string& args, int n, const Accumulator& plain,
                                                   const std::string& stem) const {
  const std::string tag = std::to_string(n);
  std::vector<fs::path> files = shards(args, n, dir_ / ("shards" + tag), stem);
  const Accumulator split = stateOf(args + " --split " + tag, dir_ / ("split" + tag), stem);
  std::reverse(files.begin(), files.end());
  const Accumulator m = merged(files, out_ / tag, stem);
  expectBitwise(m, split);
  if (n == 1) expectBitwise(m, plain);
  EXPECT_LE(relativeDifference(m, plain), 1e-13);
  // The outputs too: the EXR of the merge is the EXR of the split run, byte for byte.
  EXPECT_EQ(readAll(out_ / tag / (stem + ".exr")), readAll(dir_ / ("split" + tag) / (stem + ".exr")));
  const auto manifest = nlohmann::json::parse(readAll(out_ / tag / (stem + ".json")));
  EXPECT_EQ(manifest["shards"].size(), std::size_t(n));
  EXPECT_TRUE(manifest["check"]["passed"].get<bool>());
  return manifest;
}

TEST_F(ShardTest, MergedShardsAreBitwiseTheSplitRunAndCloseToAPlainRun) {
  const Accumulator plain = stateOf(kRun, dir_ / "plain");
  EXPECT_EQ(plain.count, 11);
  for (int n : {1, 2, 3, 7}) {
    SCOPED_TRACE("n = " + std::to_string(n));
    expectMergeIsTheSplitRun(kRun, n, plain);
  }
}

// The CSV's rings travel with the shards: a merge of --rings psa shards writes psa rings, as the split run.
TEST_F(ShardTest, MergeWritesTheShardsRings) {
  const std::vector<fs::path> files = shards(kRun + " --rings psa", 2, dir_ / "psa");
  const Outcome r = run("merge" + joined(files) + outArg());
  ASSERT_EQ(r.code, 0) << r.err;
  const Outcome split = run(kRun + " --rings psa --split 2 --out " + quoted(dir_ / "split"));
  ASSERT_EQ(split.code, 0) << split.err;
  auto rows = [](const fs::path& csv) {  // the data, without the comment lines (command, device)
    std::istringstream in(readAll(csv));
    std::string line, kept;
    while (std::getline(in, line))
      if (line.rfind('#', 0) != 0) kept += line + "\n";
    return kept;
  };
  EXPECT_EQ(rows(out_ / "jitter.radial.csv"), rows(dir_ / "split" / "jitter.radial.csv"));
  EXPECT_NE(readAll(out_ / "jitter.radial.csv").find("(PSA's rings)"), std::string::npos);
}

TEST_F(ShardTest, ARunExperimentShardsAndMerges) {
  const fs::path toml = write("two.toml", R"(name = "two"
description = "two runs"
k = 16
n = 16
realizations = 5
seed = 2
[[spectrum]]
sampler = "jitter"
[[spectrum]]
sampler = "random"
label = "white noise"
[plot]
script = "plot_radial"
)");
  std::vector<fs::path> files;
  for (int i = 0; i < 2; ++i) {
    const Outcome r =
        run("run " + quoted(toml) + " --no-plot --shard " + std::to_string(i) + "/2 --out " + quoted(dir_ / "shards"));
    ASSERT_EQ(r.code, 0) << r.err;
  }
  for (const auto& e : fs::directory_iterator(dir_ / "shards")) files.push_back(e.path());
  EXPECT_EQ(files.size(), 4u);
  // The runs of one experiment only: each run's files, but no experiment.json and no plot.
  std::vector<fs::path> jitterOnly;
  for (const auto& f : files)
    if (f.filename().string().rfind("jitter.", 0) == 0) jitterOnly.push_back(f);
  const Outcome part = run("merge" + joined(jitterOnly) + outArg("part"));
  ASSERT_EQ(part.code, 0) << part.err;
  EXPECT_NE(part.err.find("1 of its 2 runs merged"), std::string::npos) << part.err;
  EXPECT_TRUE(fs::exists(out_ / "part" / "jitter.exr"));
  EXPECT_FALSE(fs::exists(out_ / "part" / "experiment.json"));
  // All of them: experiment.json and the experiment's plot (its suite script, by name), as a whole run writes.
  const Outcome r = run("merge" + joined(files) + outArg());
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(fs::is_regular_file(out_ / "two.png")) << r.err;
  const Outcome whole = run("run " + quoted(toml) + " --no-plot --split 2 --out " + quoted(dir_ / "whole"));
  ASSERT_EQ(whole.code, 0) << whole.err;
  int exrs = 0;
  for (const auto& e : fs::directory_iterator(dir_ / "whole")) {
    if (e.path().extension() != ".exr") continue;
    EXPECT_EQ(readAll(e.path()), readAll(out_ / e.path().filename())) << e.path();
    ++exrs;
  }
  EXPECT_EQ(exrs, 2);
  const auto merged = nlohmann::json::parse(readAll(out_ / "experiment.json"));
  const auto single = nlohmann::json::parse(readAll(dir_ / "whole" / "experiment.json"));
  EXPECT_EQ(merged["experiment"], "two");
  EXPECT_EQ(merged["description"], "two runs");
  ASSERT_EQ(merged["runs"].size(), 2u);
  for (std::size_t i = 0; i < 2; ++i) {
    for (const char* field : {"label", "sampler", "manifest", "check_passed"})
      EXPECT_EQ(merged["runs"][i][field], single["runs"][i][field]) << field;
    EXPECT_TRUE(fs::is_regular_file(out_ / merged["runs"][i]["manifest"].get<std::string>()));
  }
  // --no-plot skips it.
  const Outcome noPlot = run("merge" + joined(files) + " --no-plot" + outArg("noplot"));
  ASSERT_EQ(noPlot.code, 0) << noPlot.err;
  EXPECT_TRUE(fs::exists(out_ / "noplot" / "experiment.json"));
  EXPECT_FALSE(fs::exists(out_ / "noplot" / "two.png"));
}

// analyze's inputs: 11 files of one realization each (UTK text, full precision), so that shard i takes its share
// of the files in the order given, with M = 11 uneven for every n but 1 and 11.
class AnalyzeShardTest : public ShardTest {
 protected:
  void SetUp() override {
    ShardTest::SetUp();
    for (int f = 0; f < 11; ++f) files_.push_back(pointFile("p" + std::to_string(f) + ".txt", std::uint32_t(f)));
    args_ = analyze(files_);
  }

  static std::string analyze(const std::vector<fs::path>& files, int k = 16) {
    return "analyze" + joined(files) + " -r " + std::to_string(k) + " --stem pts --checkpoint-seconds 0";
  }

  // 16 points of a realization from a fixed hash of (realization, index), written to `name`.
  fs::path pointFile(const std::string& name, std::uint32_t realization) const {
    PointSet p;
    p.n = 16, p.realizations = 1;
    for (std::uint32_t j = 0; j < 32; ++j) p.xy.push_back((realization * 0x9e3779b9u + j) * 0x85ebca6bu ^ 0xc2b2ae35u);
    const fs::path path = dir_ / name;
    writeUtkText(path, p);
    return path;
  }

  std::vector<fs::path> files_;
  std::string args_;
};

TEST_F(AnalyzeShardTest, MergedShardsAreBitwiseTheSplitRunAndCloseToAPlainRun) {
  const Accumulator plain = stateOf(args_, dir_ / "plain", "pts");
  EXPECT_EQ(plain.count, 11);
  for (int n : {1, 2, 3, 7}) {
    SCOPED_TRACE("n = " + std::to_string(n));
    const nlohmann::json manifest = expectMergeIsTheSplitRun(args_, n, plain, "pts");
    EXPECT_EQ(manifest["input"]["files"].size(), 11u);
    EXPECT_EQ(manifest["input"]["files"][10]["path"], files_[10].string());
  }
  // Shard 1 of 3 is files 3 to 6: realizations [⌊11/3⌋, ⌊22/3⌋) = [3, 7).
  const StateFile one = readStateFile(dir_ / "shards3" / "pts.shard-1-of-3.state");
  EXPECT_EQ(one.manifest["shard"]["first"], 3);
  EXPECT_EQ(one.manifest["shard"]["realizations"], 4);
}

TEST_F(AnalyzeShardTest, MergeRefusesShardsOfOtherPointsAndChangedFiles) {
  const std::vector<fs::path> two = shards(args_, 2, dir_ / "two", "pts");
  // The same file names, another realization in one of them: another fingerprint of the points.
  std::vector<fs::path> others = files_;
  others[10] = pointFile("other.txt", 99);
  const std::vector<fs::path> other = shards(analyze(others), 2, dir_ / "other", "pts");
  expectFailure("merge" + joined({two[0], other[1]}) + outArg(), 3, "input_crc32");
  const std::vector<fs::path> k32 = shards(analyze(files_, 32), 2, dir_ / "k32", "pts");
  expectFailure("merge" + joined({two[0], k32[1]}) + outArg(), 3, "k (16 vs 32)");
  expectFailure(args_ + " --shard 1/2 --measures pcf" + outArg(), 2, "--measures");
  // Merge reads the points again for its check: a file changed since the shards ran is refused.
  const std::string kept = readAll(files_[4]);
  pointFile(files_[4].filename().string(), 42);
  expectFailure("merge" + joined(two) + outArg(), 3, "changed since their shards read them");
  write(files_[4].filename().string(), kept);
  const Outcome ok = run("merge" + joined(two) + outArg());
  EXPECT_EQ(ok.code, 0) << ok.err;
}

// Rewrites a shard's manifest (with a valid checksum): what a shard of another run would say.
void editManifest(const fs::path& file, const std::function<void(nlohmann::json&)>& edit, const fs::path& to) {
  StateFile f = readStateFile(file);
  edit(f.manifest);
  writeStateFile(to, f, true);
}

TEST_F(ShardTest, MergeRefusesWhatDoesNotBelongTogether) {
  const std::vector<fs::path> two = shards(kRun, 2, dir_ / "two");
  const std::vector<fs::path> three = shards(kRun, 3, dir_ / "three");
  auto other = [&](const std::string& args, const std::string& name) {
    const fs::path dir = dir_ / name;
    const Outcome r = run(args + " --shard 1/2 --out " + quoted(dir));
    EXPECT_EQ(r.code, 0) << r.err;
    return dir / "jitter.shard-1-of-2.state";
  };
  expectFailure("merge" + joined({two[0], other(smallRun(4), "seed")}) + outArg(), 3, "seed");
  expectFailure("merge" + joined({two[0], other(smallRun(3, 32), "k")}) + outArg(), 3, "k (16 vs 32)");
  expectFailure("merge" + joined({two[0], other(kRun + " --precision fp64", "precision")}) + outArg(), 3, "precision");
  // N and the strategy change the stem's config, not the stem (-s keys the file name): the same stem, forged.
  const fs::path n = dir_ / "n.state", key = dir_ / "key.state", commit = dir_ / "commit.state";
  editManifest(
      two[1], [](nlohmann::json& m) { m["config"]["n"] = 25; }, n);
  expectFailure("merge" + joined({two[0], n}) + outArg(), 3, "n (16 vs 25)");
  editManifest(
      two[1], [](nlohmann::json& m) { m["config"]["sampler"] = "ujitter"; }, key);
  expectFailure("merge" + joined({two[0], key}) + outArg(), 3, "sampler");
  editManifest(
      two[1], [](nlohmann::json& m) { m["tool"]["commit"] = "0123456"; }, commit);
  expectFailure("merge" + joined({two[0], commit}) + outArg(), 3, "commit");
  const fs::path experiment = dir_ / "experiment.state";
  editManifest(
      two[1],
      [](nlohmann::json& m) {
        m["experiment"] = {{"name", "other"}};
      },
      experiment);
  expectFailure("merge" + joined({two[0], experiment}) + outArg(), 3, "another experiment");
  expectFailure("merge" + joined({two[0]}) + outArg(), 3, "missing shard(s) 1 of 2");
  fs::copy_file(two[0], dir_ / "copy.state");
  expectFailure("merge" + joined({two[0], two[1], dir_ / "copy.state"}) + outArg(), 3, "duplicates shard 0/2");
  expectFailure("merge" + joined({two[0], three[1], three[2]}) + outArg(), 3, "overlaps");
  // Truncated, corrupt (one bit of the state flipped), not a state file at all.
  const std::string bytes = readAll(two[1]);
  const fs::path truncated = write("truncated.state", bytes.substr(0, bytes.size() - 100));
  expectFailure("merge" + joined({two[0], truncated}) + outArg(), 3, "truncated");
  std::string flipped = bytes;
  flipped[bytes.size() - 200] ^= 1;
  const fs::path corrupt = write("corrupt.state", flipped);
  expectFailure("merge" + joined({two[0], corrupt}) + outArg(), 3, "checksum mismatch");
  const fs::path text = write("text.state", "hello\n");
  expectFailure("merge" + joined({two[0], text}) + outArg(), 3, "not a stochspec state file");
  // And the pieces that do belong together still merge.
  const Outcome ok = run("merge" + joined(two) + outArg());
  EXPECT_EQ(ok.code, 0) << ok.err;
}

TEST_F(ShardTest, ShardOptionsAreValidatedBeforeAnyWork) {
  expectFailure(kRun + " --shard 2/2" + outArg(), 2, "0 ≤ i < n");
  expectFailure(kRun + " --shard x" + outArg(), 2, "i/n");
  expectFailure(kRun + " --shard 0/12" + outArg(), 2, "would leave some empty");
  expectFailure(kRun + " --split 2 --resume" + outArg(), 2, "--resume");
}

TEST_F(ShardTest, AKilledRunResumesToTheUninterruptedResult) {
  // Long enough on lavapipe that checkpoints (every 0.1 s) happen well before the end.
  const std::string args = "spectrum -s jitter -n 1024 -m 150 -r 128 --batch 2 --seed 5";
  const Accumulator whole = stateOf(args + " --checkpoint-seconds 0", dir_ / "whole");
  const fs::path checkpoint = out_ / "jitter.checkpoint.state";
  ASSERT_TRUE(killOnceWritten(args + " --checkpoint-seconds 0.1 --keep-state" + outArg(), checkpoint))
      << "no checkpoint appeared";
  const std::int64_t done = readStateFile(checkpoint).state.count;
  EXPECT_GT(done, 0);
  EXPECT_LT(done, 150) << "the run finished before it was killed: nothing was resumed";
  EXPECT_FALSE(fs::exists(out_ / "jitter.exr"));
  const Outcome r = run(args + " --checkpoint-seconds 0.1 --resume --keep-state" + outArg());
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.err.find("resuming after"), std::string::npos) << r.err;
  expectBitwise(readStateFile(out_ / "jitter.state").state, whole);
  EXPECT_FALSE(fs::exists(checkpoint)) << "a finished run leaves no checkpoint";
}

TEST_F(ShardTest, ResumeRefusesTheCheckpointOfAnotherRun) {
  const std::vector<fs::path> one = shards(smallRun(4), 2, dir_ / "seed4");
  fs::create_directories(out_);
  const fs::path checkpoint = out_ / "jitter.checkpoint.state";
  editManifest(
      one[0], [](nlohmann::json& m) { m["kind"] = "checkpoint"; }, checkpoint);
  const Outcome r = run(kRun + " --resume" + outArg());
  EXPECT_EQ(r.code, 3) << r.err;
  EXPECT_NE(r.err.find("the checkpoint is of another run"), std::string::npos) << r.err;
  std::size_t files = 0;
  for (const auto& e : fs::directory_iterator(out_)) files += e.path() != checkpoint;
  EXPECT_EQ(files, 0u) << "nothing written beside the refused checkpoint";
}

TEST_F(ShardTest, LavapipeListedTwiceIsBitwiseTheTwoPartRun) {
  const Accumulator split = stateOf(kRun + " --split 2", dir_ / "split");
  const Outcome r = run("--device 0,0 " + kRun + " --keep-state" + outArg());
  ASSERT_EQ(r.code, 0) << r.err;
  expectBitwise(readStateFile(out_ / "jitter.state").state, split);
  const auto manifest = nlohmann::json::parse(readAll(out_ / "jitter.json"));
  ASSERT_EQ(manifest["devices"].size(), 2u);
  EXPECT_EQ(manifest["devices"][0]["realizations"], 5);
  EXPECT_EQ(manifest["devices"][1]["realizations"], 6);
  EXPECT_FALSE(manifest["devices"][1]["device"]["name"].get<std::string>().empty());
}

}  // namespace
}  // namespace stochspec
