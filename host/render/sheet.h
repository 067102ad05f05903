// Comparison sheets (experiments/fig7.toml, fig8.toml, fig9.toml): one scene rendered with several strategies at
// several sample counts, against a reference.
#pragma once

#include <toml++/toml.h>

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace stochspec {

struct Sheet {
  std::string file, name, title;
  std::filesystem::path scene, plot;
  std::vector<std::string> strategies;
  std::vector<int> spps;
  int referenceSpp = 4096;
  std::uint32_t seed = 1;
  std::string costStrategy = "random";
};

// A TOML file with a [sheet] table is a sheet, anything else a scene.
bool isSheet(const toml::table& t);

// Reads and validates the [sheet] table of `root`, parsed from `file`: unknown keys and bad values are
// Error(Exit::usage) with `file:line`. The scene it names is not read here.
Sheet loadSheet(const std::string& file, const toml::table& root);

}  // namespace stochspec
