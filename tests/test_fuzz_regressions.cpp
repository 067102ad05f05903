// Inputs that made a fuzz target (fuzz/) find a crash, kept in fuzz/regressions/<target>/ (scripts/fuzz.sh replays
// them too): each is now rejected with the documented Error and exit code.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "common/error.h"
#include "integrate/integrate_experiment.h"
#include "io/toml_fields.h"

namespace stochspec {
namespace {

std::string regression(const std::string& target, const std::string& name) {
  return (std::filesystem::path(STOCHSPEC_SOURCE_DIR) / "fuzz" / "regressions" / target / name).string();
}

// The Error that `load` throws (a test failure when it throws none).
template <class Load>
Error errorOf(Load&& load) {
  try {
    load();
  } catch (const Error& e) {
    return e;
  }
  ADD_FAILURE() << "expected an Error";
  return Error(Exit::ok, "");
}

// toml++ 3.3.0 asserts on this in its own debug builds (marzer/tomlplusplus#301); the release library that
// stochspec links reports it.
TEST(FuzzRegressions, NulInATableHeaderIsASyntaxError) {
  const std::string file = regression("experiment", "table-header-nul.toml");
  const Error e = errorOf([&] { parseExperimentFile(file); });
  EXPECT_EQ(e.code(), Exit::input);
  EXPECT_EQ(std::string(e.what()).rfind(file + ":2: ", 0), 0u) << e.what();
}

// toml++ 3.3.0 reaches __builtin_unreachable() on this (marzer/tomlplusplus#190): undefined behaviour in the
// library Debian 12 ships, which in its release build reports the error.
TEST(FuzzRegressions, NonAsciiTextAfterAKeyIsASyntaxError) {
  const std::string file = regression("experiment", "non-ascii-after-key.toml");
  const Error e = errorOf([&] { parseExperimentFile(file); });
  EXPECT_EQ(e.code(), Exit::input);
  EXPECT_EQ(std::string(e.what()).rfind(file + ":2: ", 0), 0u) << e.what();
}

// Was std::out_of_range from ns.at(0) ("internal error: vector::_M_range_check", exit 1).
TEST(FuzzRegressions, Fig10WithoutNIsAUsageError) {
  const Error e = errorOf([] { loadIntegrateExperiment(regression("integrate", "fig10-without-n.toml")); });
  EXPECT_EQ(e.code(), Exit::usage);
  EXPECT_NE(std::string(e.what()).find("'n'"), std::string::npos) << e.what();
}

}  // namespace
}  // namespace stochspec
