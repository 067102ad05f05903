// Robustness (output side): a run that fails part way, or is interrupted by a signal, leaves nothing it did not
// finish and never touches what earlier runs wrote (host/io/atomic_file.h). Real processes and real signals; every
// wait is bounded.
#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "cli_harness.h"

extern char** environ;

namespace stochspec {
namespace {

using namespace std::chrono_literals;

class RobustnessOutput : public CliTest {
 protected:
  RobustnessOutput() : CliTest("stochspec-robust-out-") {}

  // Every regular file under out_, relative name → contents.
  std::map<std::string, std::string> snapshot() const {
    std::map<std::string, std::string> files;
    if (!fs::exists(out_)) return files;
    for (const auto& e : fs::recursive_directory_iterator(out_))
      if (e.is_regular_file()) files[fs::relative(e.path(), out_).string()] = readAll(e.path());
    return files;
  }

  // Temporaries (`*.tmp-*`, probe files) anywhere in the test folder.
  std::vector<std::string> temporaries() const {
    std::vector<std::string> found;
    for (const auto& e : fs::recursive_directory_iterator(dir_)) {
      const std::string name = e.path().filename().string();
      if (name.find(".tmp-") != std::string::npos || name.find(".stochspec-probe") != std::string::npos)
        found.push_back(e.path().string());
    }
    return found;
  }

  static std::string experiment(const std::string& name) {
    return quoted((fs::path(STOCHSPEC_SOURCE_DIR) / "experiments" / name).string());
  }

  // Starts `stochspec args…` with stdout and stderr in logs/, the cleanup signals at their defaults, in a process
  // group of its own (as a shell's job), so that a signal can reach its plot script too.
  pid_t start(const std::vector<std::string>& args) const {
    std::vector<std::string> argv = {STOCHSPEC_BINARY};
    argv.insert(argv.end(), args.begin(), args.end());
    std::vector<char*> cargv;
    for (std::string& a : argv) cargv.push_back(a.data());
    cargv.push_back(nullptr);
    posix_spawn_file_actions_t files;
    posix_spawn_file_actions_init(&files);
    posix_spawn_file_actions_addopen(&files, 1, (dir_ / "logs" / "stdout").c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    posix_spawn_file_actions_addopen(&files, 2, (dir_ / "logs" / "stderr").c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    posix_spawnattr_t attr;
    posix_spawnattr_init(&attr);
    sigset_t defaults, none;
    sigemptyset(&defaults);
    for (int sig : {SIGINT, SIGTERM, SIGHUP}) sigaddset(&defaults, sig);
    sigemptyset(&none);
    posix_spawnattr_setsigdefault(&attr, &defaults);  // even under nohup or a shell that ignores SIGINT
    posix_spawnattr_setsigmask(&attr, &none);
    posix_spawnattr_setpgroup(&attr, 0);
    posix_spawnattr_setflags(&attr, POSIX_SPAWN_SETSIGDEF | POSIX_SPAWN_SETSIGMASK | POSIX_SPAWN_SETPGROUP);
    pid_t pid = -1;
    const int err = posix_spawn(&pid, STOCHSPEC_BINARY, &files, &attr, cargv.data(), environ);
    posix_spawn_file_actions_destroy(&files);
    posix_spawnattr_destroy(&attr);
    return err == 0 ? pid : -1;
  }

  // Polls `ready` every 5 ms for at most `limit`.
  static bool waitFor(const std::function<bool()>& ready, std::chrono::milliseconds limit) {
    for (const auto end = std::chrono::steady_clock::now() + limit; std::chrono::steady_clock::now() < end;) {
      if (ready()) return true;
      std::this_thread::sleep_for(5ms);
    }
    return ready();
  }

  // The exit code of `pid` within `limit`, else -1 (its process group killed, it reaped); a death by signal is
  // -signal.
  static int exitCode(pid_t pid, std::chrono::milliseconds limit) {
    int status = 0;
    if (!waitFor([&] { return ::waitpid(pid, &status, WNOHANG) == pid; }, limit)) {
      ::kill(-pid, SIGKILL);
      ::waitpid(pid, &status, 0);
      return -1;
    }
    return WIFEXITED(status) ? WEXITSTATUS(status) : -WTERMSIG(status);
  }

  // Starts `stochspec args…`, sends `sig` to its process group (as a terminal or `timeout` does) once `ready`
  // holds, and returns its exit code; nothing when it ended first, or `ready` did not hold within 120 s.
  std::optional<int> interrupt(const std::vector<std::string>& args, const std::function<bool()>& ready,
                               int sig) const {
    const pid_t pid = start(args);
    if (pid <= 0) return std::nullopt;
    int status = 0;
    bool ended = false;
    const bool seen = waitFor([&] { return ready() || (ended = ::waitpid(pid, &status, WNOHANG) == pid); }, 120s);
    if (ended) return std::nullopt;
    ::kill(-pid, sig);
    const int code = exitCode(pid, 30s);
    return seen ? std::optional<int>(code) : std::nullopt;
  }

  // A temporary of `target` that has bytes in it: the run is writing.
  static bool writing(const fs::path& target) {
    std::error_code ec;
    for (const auto& e : fs::directory_iterator(target.parent_path(), ec))
      if (e.path().filename().string().rfind(target.filename().string() + ".tmp-", 0) == 0 && e.file_size(ec) > 0)
        return true;
    return false;
  }
};

// `spectrum` writes .exr and .csv, then the points, then the manifest: the points' name is taken by a folder, so
// the run fails after two files were written. None of them may appear, nor the output folder the run created.
TEST_F(RobustnessOutput, SpectrumFailingMidwayLeavesNoFileAndNoFolder) {
  fs::create_directories(dir_ / "taken");
  expectFailure("spectrum -s jitter -n 64 -m 3 -r 64 --dump-points " + quoted(dir_ / "taken") + outArg("a/b"), 4,
                "taken: Is a directory");
  EXPECT_FALSE(fs::exists(out_)) << "the run created it, and it failed";
  EXPECT_TRUE(fs::is_empty(dir_ / "taken"));
  EXPECT_EQ(temporaries(), std::vector<std::string>{});
}

// The same with a verb that needs no device: fig11.csv is written, then fig11.json cannot be.
TEST_F(RobustnessOutput, TheoryFailingMidwayLeavesNoFile) {
  fs::create_directories(out_ / "fig11.json");
  expectFailure("theory " + experiment("fig11.toml") + " --no-plot" + outArg(), 4, "fig11.json");
  EXPECT_FALSE(fs::exists(out_ / "fig11.csv"));
  EXPECT_EQ(temporaries(), std::vector<std::string>{});
}

// A rerun replaces only its own files, and only when it succeeds: a failed rerun (after it had replaced two of its
// files) puts them back byte for byte, and files that are not the run's are never touched.
TEST_F(RobustnessOutput, RerunKeepsOtherFilesAndFailedRerunKeepsOldResults) {
  fs::create_directories(out_);
  std::ofstream(out_ / "notes.txt") << "not stochspec's";
  const std::string args = "spectrum -s jitter -n 64 -m 3 -r 64" + outArg();
  Outcome r = run(args);
  ASSERT_EQ(r.code, 0) << r.err;
  const auto first = snapshot();
  ASSERT_EQ(first.size(), 4u);

  fs::create_directories(out_ / "taken");
  r = run(args + " --seed 2 --dump-points " + quoted(out_ / "taken"));
  EXPECT_EQ(r.code, 4) << r.err;
  EXPECT_TRUE(snapshot() == first) << "a failed rerun changed earlier results";
  EXPECT_EQ(temporaries(), std::vector<std::string>{});

  fs::remove(out_ / "taken");
  r = run(args + " --seed 2");
  ASSERT_EQ(r.code, 0) << r.err;
  const auto second = snapshot();
  ASSERT_EQ(second.size(), 4u);
  EXPECT_EQ(second.at("notes.txt"), "not stochspec's");
  EXPECT_NE(second.at("jitter.json"), first.at("jitter.json"));
  EXPECT_NE(second.at("jitter.exr"), first.at("jitter.exr"));
}

// `render`'s reference image is a cache: once finished it stays, though the render after it fails.
TEST_F(RobustnessOutput, FailedRenderKeepsItsFinishedReference) {
  fs::create_directories(out_ / "fig7-defocus-jitter-1spp.json");
  const Outcome r = run("render " + experiment("scenes/fig7-defocus.toml") + " --spp 1 --reference-spp 4" + outArg());
  EXPECT_EQ(r.code, 4) << r.err;
  const auto files = snapshot();
  ASSERT_EQ(files.size(), 1u);
  EXPECT_EQ(files.begin()->first.rfind("reference/fig7-defocus-", 0), 0u) << files.begin()->first;
  EXPECT_EQ(temporaries(), std::vector<std::string>{});
}

// Exit code 7 keeps its documented meaning: the data files are written, then the plot script fails.
TEST_F(RobustnessOutput, PlotFailureKeepsTheDataFiles) {
  ::setenv("STOCHSPEC_PYTHON", "false", 1);
  const Outcome r = run("theory " + experiment("fig11.toml") + outArg());
  ::unsetenv("STOCHSPEC_PYTHON");
  EXPECT_EQ(r.code, 7) << r.err;
  EXPECT_NE(r.err.find("plot script failed"), std::string::npos) << r.err;
  EXPECT_TRUE(fs::is_regular_file(out_ / "fig11.csv"));
  EXPECT_TRUE(fs::is_regular_file(out_ / "fig11.json"));
  EXPECT_EQ(outputFiles(), 2u);
  EXPECT_EQ(temporaries(), std::vector<std::string>{});
}

// SIGTERM and SIGINT while `points` streams a large file: the temporary goes, earlier files stay, and the exit
// code is 128 + signal.
class InterruptedPoints : public RobustnessOutput, public ::testing::WithParamInterface<int> {};

TEST_P(InterruptedPoints, LeaveNothingNew) {
  const int sig = GetParam();
  fs::create_directories(out_);
  std::ofstream(out_ / "earlier.txt") << "an earlier result";
  const auto before = snapshot();
  const fs::path target = out_ / "x.txt";
  const auto code = interrupt(
      {"points", "-s", "random", "-n", "65536", "-m", "200", "-o", target.string()}, [&] { return writing(target); },
      sig);
  ASSERT_TRUE(code) << "no temporary of " << target << " appeared while it ran";
  EXPECT_EQ(*code, 128 + sig) << readAll(dir_ / "logs" / "stderr");
  EXPECT_NE(readAll(dir_ / "logs" / "stderr").find("stochspec: interrupted"), std::string::npos);
  EXPECT_TRUE(snapshot() == before);
  EXPECT_EQ(temporaries(), std::vector<std::string>{});
}

INSTANTIATE_TEST_SUITE_P(Signals, InterruptedPoints, ::testing::Values(SIGTERM, SIGINT),
                         [](const auto& p) { return p.param == SIGTERM ? "SIGTERM" : "SIGINT"; });

// The same while the plot script writes its figure, the signal sent to the job as a terminal or `timeout` does:
// the data files were written before the script started and stay (as with exit code 7); the figure's temporary
// goes, and the code is still 128 + signal.
class InterruptedPlot : public RobustnessOutput, public ::testing::WithParamInterface<int> {};

TEST_P(InterruptedPlot, KeepsTheDataFilesOnly) {
  const int sig = GetParam();
  std::optional<int> code;
  for (int attempt = 0; attempt < 3 && !code; ++attempt) {  // the figure's temporary lives a fraction of a second
    fs::remove_all(out_);
    code = interrupt(
        {"theory", (fs::path(STOCHSPEC_SOURCE_DIR) / "experiments" / "fig11.toml").string(), "--out", out_.string()},
        [&] { return writing(out_ / "fig11.png"); }, sig);
  }
  ASSERT_TRUE(code) << "the plot script was never seen writing";
  EXPECT_EQ(*code, 128 + sig) << readAll(dir_ / "logs" / "stderr");
  EXPECT_TRUE(fs::is_regular_file(out_ / "fig11.csv"));
  EXPECT_TRUE(fs::is_regular_file(out_ / "fig11.json"));
  EXPECT_TRUE(waitFor([&] { return temporaries().empty(); }, 10s)) << temporaries().front();
  EXPECT_EQ(outputFiles(), 2u);
}

INSTANTIATE_TEST_SUITE_P(Signals, InterruptedPlot, ::testing::Values(SIGTERM, SIGINT),
                         [](const auto& p) { return p.param == SIGTERM ? "SIGTERM" : "SIGINT"; });

// SIGHUP while `spectrum` computes (its output folder exists, nothing is written yet): the folder it created goes.
TEST_F(RobustnessOutput, InterruptedSpectrumRemovesTheFolderItCreated) {
  const auto code = interrupt(
      {"spectrum", "-s", "random", "-n", "4096", "-m", "200", "-r", "256", "--out", (out_ / "new").string()},
      [&] { return fs::exists(out_ / "new"); }, SIGHUP);
  ASSERT_TRUE(code) << "the output folder never appeared while it ran";
  EXPECT_EQ(*code, 128 + SIGHUP) << readAll(dir_ / "logs" / "stderr");
  EXPECT_FALSE(fs::exists(out_));
}

}  // namespace
}  // namespace stochspec
