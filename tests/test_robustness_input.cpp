// Robustness (input side): hostile and mistaken values for every verb, each a documented failure (exit code, one
// `stochspec: ` line naming the problem and its limit, nothing written), and the few that must now work.
#include <nlohmann/json.hpp>

#include "cli_harness.h"

namespace stochspec {
namespace {

class HostileInput : public CliTest {
 protected:
  HostileInput() : CliTest("stochspec-hostile-") {}

  static fs::path experiment(const std::string& name) { return fs::path(STOCHSPEC_SOURCE_DIR) / "experiments" / name; }
  static std::string scene() { return quoted(experiment("scenes/fig7-defocus.toml")); }

  // `verb FILE --out OUT` with `text` as FILE fails with `code` and a message that contains `mustContain`.
  void expectFileFailure(const std::string& verb, const std::string& text, int code, const std::string& mustContain) {
    const fs::path file = write("e.toml", text);
    expectFailure(verb + " " + quoted(file) + outArg(), code, mustContain);
  }
};

const std::string kRun = "k = 16\nn = 16\nrealizations = 2\n[[spectrum]]\nsampler = \"random\"\n";
const std::string kTheory = "kind = \"fig4\"\nn = 16\nk = 16\nrealizations = 2\nsigmas = [0.1]\n";
const std::string kIntegrate = "strategies = [\"random\"]\nintegrands = [\"I\"]\nn = [16]\nrealizations = 2\n";

// ---- the cases ------------------------------------------------------------------------------------------

TEST_F(HostileInput, RenderSppIsCappedBeforeAnyWork) {
  expectFailure("render " + scene() + " -s random --spp 1000000000 --no-reference" + outArg(), 2,
                "--spp: samples per pixel must be in [1, 2^16] (got 1000000000)");
  expectFailure("render " + scene() + " --reference-spp 99999999999999999999" + outArg(), 2, "--reference-spp");
}

TEST_F(HostileInput, TinyFrequencyGridsPassTheirOwnCheck) {
  for (const char* k : {"2", "4"}) {
    SCOPED_TRACE(k);
    const Outcome r = run("spectrum -s jitter -n 16 -m 3 -r " + std::string(k) + outArg());
    ASSERT_EQ(r.code, 0) << r.err;
    const auto manifest = nlohmann::json::parse(readAll(out_ / "jitter.json"));
    EXPECT_TRUE(manifest["check"]["passed"].get<bool>()) << manifest["check"];
  }
}

TEST_F(HostileInput, IntegrationSizesAreCheckedBeforeAllocation) {
  for (const char* size : {"-m 65536 --instances 65536", "-m 46341 --instances 46341"}) {
    SCOPED_TRACE(size);
    expectFailure("integrate -s random --integrand I -n 16 " + std::string(size) + outArg(), 2,
                  "realizations, more than the 2^24 one integration run holds");
  }
  expectFileFailure("integrate",
                    "strategies = [\"random\"]\nintegrands = [\"I\"]\nn = [16]\n"
                    "instances = 65536\nrealizations = 65536\n",
                    2, "e.toml:4: instances × M");
}

TEST_F(HostileInput, IntegersOutOfRangeAreRejectedNotWrapped) {
  expectFileFailure("theory", "kind = \"fig4\"\nn = 4294967552\nsigmas = [0.1]\n", 2,
                    "e.toml:2: 'n' must be in [1, 2^24] (got 4294967552)");
  expectFileFailure("integrate", "strategies = [\"random\"]\nintegrands = [\"I\"]\nn = [4294967312]\n", 2,
                    "e.toml:3: 'n' must be in [1, 2^24] (got 4294967312)");
  expectFileFailure("integrate", kIntegrate + "seed = -1\n", 2, "e.toml:5: 'seed' must be in [0, 2^32 - 1]");
  expectFileFailure("run", "seed = -1\n" + kRun, 2, "e.toml:1: 'seed'");
  expectFileFailure("run", "n = 4294967552\n[[spectrum]]\nsampler = \"random\"\n", 2, "e.toml:1: 'n'");
}

TEST_F(HostileInput, AStringWhereANumberBelongsIsAnError) {
  expectFileFailure("integrate", kIntegrate + "instances = \"10\"\n", 2, "e.toml:5: 'instances' must be an integer");
  expectFileFailure("integrate",
                    "strategies = [\"random\"]\nintegrands = [\"I\"]\nn = [16]\nrealizations = \"100000\"\n", 2,
                    "e.toml:4: 'realizations' must be an integer");
  expectFileFailure("run", "k = \"16\"\n[[spectrum]]\nsampler = \"random\"\n", 2, "e.toml:1: 'k' must be an integer");
  expectFileFailure("theory", "kind = \"fig11\"\nsigmas = [0.1]\nsamples = \"9\"\n", 2, "e.toml:3: 'samples'");
}

TEST_F(HostileInput, UnknownKeysAreRejectedWithTheirLine) {
  expectFileFailure("run", "realisations = 5000000\n" + kRun, 2, "e.toml:1: unknown key 'realisations'");
  expectFileFailure("theory", kTheory + "realisations = 5000000\n", 2, "e.toml:6: unknown key 'realisations'");
  expectFileFailure("integrate", kIntegrate + "realisations = 5000000\n", 2, "e.toml:5: unknown key 'realisations'");
  expectFileFailure("integrate", "kind = \"fig10\"\nn = [16]\nbetas = [0.5]\nsigmas = [0.1]\nstrategies = []\n", 2,
                    "e.toml:5: unknown key 'strategies'");
  expectFileFailure("render", "[sheet]\nscene = \"s.toml\"\nstrategies = [\"random\"]\nspp = [4]\nsp = [4]\n", 2,
                    "e.toml:5: unknown key 'sp'");
  expectFileFailure("render", "[sheet]\nscene = \"s.toml\"\nstrategies = [\"random\"]\nspp = [4]\n[extra]\n", 2,
                    "e.toml:5: unknown table [extra]");
}

TEST_F(HostileInput, NonFiniteNumbersAreRejected) {
  expectFileFailure("integrate", "kind = \"fig10\"\nn = [16]\nbetas = [0.5]\nsigmas = [0.1]\nzone_k = nan\n", 2,
                    "e.toml:5: 'zone_k' must be finite (got nan)");
  expectFileFailure("integrate", "kind = \"fig10\"\nn = [16]\nbetas = [0.5]\nsigmas = [inf]\n", 2,
                    "e.toml:4: 'sigmas' must hold finite numbers");
  expectFileFailure("theory", "kind = \"fig11\"\nsigmas = [0.1]\nomega_max = inf\n", 2, "e.toml:3: 'omega_max'");
  expectFailure("spectrum -s gjitter:nan -n 16" + outArg(), 2, "is not a number");
}

TEST_F(HostileInput, SamplerParametersThatWouldSaturateAreRejected) {
  expectFailure("spectrum -s bjitter:1e12 -n 16 -m 2 -r 16" + outArg(), 2, "σ must be in [0, 1000] grid spacings");
  expectFailure("points -s gjitter:1001 -n 16 -o " + quoted(out_ / "p.txt"), 2, "σ must be in [0, 1000]");
  expectFailure("integrate -s ugjitter:0.5,1e300 --integrand I -n 16" + outArg(), 2, "σ must be in [0, 1000]");
  expectFileFailure("theory", "kind = \"fig4\"\nn = 16\nk = 16\nsigmas = [0.1, 2000.0]\n", 2,
                    "e.toml:4: sampler 'gjitter:2000'");
}

TEST_F(HostileInput, NamesCannotLeaveTheOutputFolder) {
  const std::string escaped = "name = \"../../escaped-run\"\n";
  expectFileFailure("run", escaped + kRun, 2, "e.toml:1: 'name' must be a plain file name");
  expectFileFailure("theory", escaped + kTheory, 2, "e.toml:1: 'name' must be a plain file name");
  expectFileFailure("integrate", escaped + kIntegrate, 2, "e.toml:1: 'name' must be a plain file name");
  expectFileFailure("run", "name = \"\"\n" + kRun, 2, "e.toml:1:");
  expectFailure("analyze " + quoted(write("p.txt", "0.5 0.5\n")) + " --stem ../x" + outArg(), 2, "plain file name");
  EXPECT_FALSE(fs::exists(dir_.parent_path().parent_path() / "escaped-run"));
}

TEST_F(HostileInput, AnExperimentFileCannotRunItsOwnCode) {
  const fs::path marker = dir_ / "ran";
  write("evil.py", "open(" + quoted(marker.string()) + ", 'w').write('ran')\n");
  for (const std::string& script :
       std::vector<std::string>{"evil.py", "evil", (dir_ / "evil.py").string(), "../experiments/plot_radial"}) {
    SCOPED_TRACE(script);
    expectFileFailure("run", kRun + "[plot]\nscript = \"" + script + "\"\n", 2,
                      "e.toml:7: '" + script + "' is not one of the suite's plot scripts");
    expectFileFailure("theory", "kind = \"departures\"\nthresholds = [0.1]\n[plot]\nscript = \"" + script + "\"\n", 2,
                      "e.toml:4:");
    expectFileFailure("integrate", kIntegrate + "[plot]\nscript = \"" + script + "\"\n", 2, "e.toml:6:");
    expectFileFailure("render",
                      "[sheet]\nscene = \"s.toml\"\nstrategies = [\"random\"]\nspp = [4]\nplot = \"" + script + "\"\n",
                      2, "e.toml:5:");
  }
  EXPECT_FALSE(fs::exists(marker));
  // A script of the user's runs when the command line names it.
  const fs::path file = write("e.toml", "kind = \"departures\"\nthresholds = [0.1]\n");
  const Outcome r = run("theory " + quoted(file) + " --plot-script " + quoted(dir_ / "evil.py") + outArg());
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(fs::exists(marker));
}

TEST_F(HostileInput, PointSetsTooLargeForMemoryAreRejectedFirst) {
  expectFailure("points -s random -n 4194304 -m 1000 -o " + quoted(out_ / "x.txt"), 2,
                "points: N × M = 4194304 × 1000 points, more than the 2^26 it holds in memory at once");
  expectFailure("spectrum -s random -n 65536 -m 100000 --dump-points " + quoted(out_ / "d.txt") + outArg(), 2,
                "--dump-points: N × M = 65536 × 100000 points");
}

TEST_F(HostileInput, PointFileReadsAreBounded) {
  expectFailure("analyze /dev/zero --format raw" + outArg(), 3,
                "cannot read /dev/zero: longer than 2^30 bytes, the most read from one point file");
  // A regular file is refused by its size, before it is read (sparse: it takes no disk).
  const fs::path big = dir_ / "big.raw";
  std::ofstream(big, std::ios::binary).put(0);
  fs::resize_file(big, (1ULL << 30) + 8);
  expectFailure("analyze " + quoted(big) + outArg(), 3, "longer than 2^30 bytes");
}

TEST_F(HostileInput, Fig10WithoutNNamesTheFile) {
  expectFileFailure("integrate", "kind = \"fig10\"\nbetas = [0.5]\nsigmas = [0.1]\n", 2,
                    "e.toml:1: fig10 needs 'n', a list of one point count");
}

TEST_F(HostileInput, AFolderIsNotAnExperimentFile) {
  fs::create_directories(dir_ / "folder.toml");
  const std::string folder = quoted(dir_ / "folder.toml");
  for (const char* verb : {"run", "theory", "integrate", "render"}) {
    SCOPED_TRACE(verb);
    expectFailure(std::string(verb) + " " + folder + outArg(), 3, "folder.toml: it is a directory");
  }
}

TEST_F(HostileInput, AnEmptyFileNameIsAUsageError) {
  for (const char* verb : {"run", "theory", "integrate"}) {
    SCOPED_TRACE(verb);
    expectFailure(std::string(verb) + " ''" + outArg(), 2, "experiment: the experiment file must not be empty");
  }
  expectFailure("render ''" + outArg(), 2, "file: the scene file must not be empty");
  expectFailure("analyze ''" + outArg(), 2, "files: a point file name must not be empty");
}

TEST_F(HostileInput, AnUnknownVerbIsNamed) {
  expectFailure("spectrun -s random" + outArg(), 2,
                "unknown verb 'spectrun'; did you mean 'spectrum'? (verbs: devices, spectrum,");
  expectFailure("--device 0 foo", 2, "unknown verb 'foo'");
}

TEST_F(HostileInput, MessagesStateTheRealLimit) {
  expectFailure("spectrum -s random -m 1000000000" + outArg(), 2,
                "--realizations: the number of realizations M must be in [1, 10^8] (got 1000000000)");
  expectFailure("points -s random -m 0 -o " + quoted(out_ / "p.txt"), 2, "must be in [1, 10^8] (got 0)");
  expectFailure("spectrum -s random -r 16384" + outArg(), 2, "the frequency grid K must be in [2, 8192]");
  expectFailure("spectrum -s random -r 30 -n 4294967552" + outArg(), 2, "[1, 2^24] (got 4294967552)");
}

TEST_F(HostileInput, AnEmptyOutputFolderIsAUsageError) {
  for (const std::string& verb : std::vector<std::string>{
           "spectrum -s random", "run " + quoted(write("r.toml", kRun)), "theory " + quoted(write("t.toml", kTheory)),
           "integrate -s random", "analyze " + quoted(write("p.txt", "0.5 0.5\n")), "bench --quick",
           "render " + scene()}) {
    SCOPED_TRACE(verb);
    expectFailure(verb + " --out ''", 2, "--out: the output folder must not be empty");
  }
  expectFailure("points -s random -o ''", 2, "--output: the output file must not be empty");
  expectFailure("spectrum -s random --dump-points ''" + outArg(), 2,
                "--dump-points: the points file must not be empty");
  expectFailure("bench --json ''" + outArg(), 2, "--json: the JSON file must not be empty");
}

// Every experiment the suite ships passes validation: each fails only at its (unwritable) output folder.
TEST_F(HostileInput, TheSuitesOwnExperimentsAreValid) {
  const fs::path blocker = write("blocker", "a file, not a folder\n");
  const std::pair<const char*, const char*> files[] = {
      {"run", "fig2.toml"},       {"run", "samplers.toml"},   {"run", "theory_radial.toml"},
      {"theory", "fig4.toml"},    {"theory", "fig11.toml"},   {"theory", "departures.toml"},
      {"integrate", "fig5.toml"}, {"integrate", "fig6.toml"}, {"integrate", "fig10.toml"},
      {"render", "fig7.toml"},    {"render", "fig8.toml"},    {"render", "fig9.toml"}};
  for (const auto& [verb, file] : files) {
    SCOPED_TRACE(file);
    expectFailure(std::string(verb) + " " + quoted(experiment(file)) + " --out " + quoted(blocker / "x"), 4,
                  "cannot create " + (blocker / "x").string());
  }
}

// ---- more of the same classes -----------------------------------------------------------------------------------

// Every integer option: not a number, a fraction, an exponent, negative, zero, beyond 64 bits.
TEST_F(HostileInput, IntegerOptionsAreCheckedAsText) {
  const std::string points = " -o " + quoted(out_ / "p.txt");
  const std::pair<std::string, std::string> options[] = {
      {"spectrum -s random -n", "--points"},        {"spectrum -s random -m", "--realizations"},
      {"spectrum -s random -r", "--resolution"},    {"spectrum -s random --seed", "--seed"},
      {"spectrum -s random --batch", "--batch"},    {"integrate -s random -n", "--points"},
      {"integrate -s random -m", "--realizations"}, {"integrate -s random --instances", "--instances"},
      {"render " + scene() + " --spp", "--spp"},    {"bench --repetitions", "--repetitions"},
      {"analyze x.txt -r", "--resolution"}};
  for (const auto& [command, option] : options)
    for (const char* value : {"abc", "1.5", "1e3", "-7", "99999999999999999999"}) {
      SCOPED_TRACE(command + " " + value);
      expectFailure(command + " " + value + outArg(), 2, option + ": ");
    }
  expectFailure("points -s random -n 0" + points, 2, "--points: the number of points N must be in [1, 2^24] (got 0)");
  expectFailure("points -s random --seed 4294967296" + points, 2, "--seed: the seed must be in [0, 2^32 - 1]");
}

TEST_F(HostileInput, WrongTypesAndShapesInFiles) {
  expectFileFailure("run", "gallery = \"yes\"\n" + kRun, 2, "e.toml:1: 'gallery' must be true or false");
  expectFileFailure("run", "k = 16\nspectrum = 3\n", 2, "e.toml:2: 'spectrum' must be a list of tables");
  expectFileFailure("run", "plot = \"plot_radial\"\n" + kRun, 2, "e.toml:1: 'plot' must be a table");
  expectFileFailure("run", kRun + "label = [\"a\"]\n", 2, "e.toml:6: 'label' must be a string");
  expectFileFailure("integrate", kIntegrate + "slopes = 1\n", 2, "e.toml:5: 'slopes' must be true or false");
  expectFileFailure("integrate", "strategies = \"random\"\nintegrands = [\"I\"]\nn = [16]\n", 2,
                    "e.toml:1: 'strategies' must be an array");
  expectFileFailure("integrate", "strategies = [\"random\"]\nintegrands = [\"I\"]\nn = [16.5]\n", 2,
                    "e.toml:3: 'n' must hold integers");
  expectFileFailure("theory", "kind = 4\n", 2, "e.toml:1: 'kind' must be a string");
  expectFileFailure("render", "[sheet]\nscene = \"s.toml\"\nstrategies = [\"random\"]\nspp = [4, 100000]\n", 2,
                    "e.toml:4: 'spp' must be in [1, 2^16] (got 100000)");
  expectFileFailure("render",
                    "[sheet]\nscene = \"s.toml\"\nstrategies = [\"random\"]\nspp = [4]\nreference_spp = 1000000000\n",
                    2, "e.toml:5: 'reference_spp' must be in [1, 2^16]");
}

TEST_F(HostileInput, DuplicateKeysAreMalformedFiles) {
  expectFileFailure("run", "k = 16\nk = 32\n[[spectrum]]\nsampler = \"random\"\n", 3, "e.toml:2:");
  expectFileFailure("integrate", kIntegrate + "n = [64]\n", 3, "e.toml:5:");
}

TEST_F(HostileInput, SceneNamesArePlainFileNames) {
  const std::string text = readAll(experiment("scenes/fig7-defocus.toml"));
  const std::string renamed = "name = \"../x\"" + text.substr(text.find('\n', text.find("name = ")));
  expectFailure("render " + quoted(write("s.toml", renamed)) + outArg(), 2, "'name' must be a plain file name");
}

TEST_F(HostileInput, RepeatedRenderSettingsAreRejected) {
  expectFailure("render " + scene() + " --effect defocus=on --effect defocus=off --explain" + outArg(), 2,
                "--effect defocus is given twice");
  expectFailure("render " + scene() + " --domain lens=random --domain lens=jitter --explain" + outArg(), 2,
                "--domain lens is given twice");
  expectFailure("analyze " + quoted(write("p.txt", "0.5 0.5\n")) + " --stem ''" + outArg(), 2,
                "--stem: the output stem must not be empty");
}

TEST_F(HostileInput, PlotScriptOnlyWhereThereIsAPlot) {
  expectFailure("integrate -s random --plot-script " + quoted(write("p.py", "")) + outArg(), 2,
                "--plot-script needs an experiment file");
  expectFailure("render " + scene() + " --plot-script " + quoted(write("p.py", "")) + outArg(), 2,
                "--plot-script needs a sheet file");
  expectFailure("run " + quoted(write("r.toml", kRun)) + " --plot-script " + quoted(dir_ / "none.py") + outArg(), 2,
                "--plot-script");
}

}  // namespace
}  // namespace stochspec
