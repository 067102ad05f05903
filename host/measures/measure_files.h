// What `stochspec measure` and `analyze --measures` write (docs/measures.md): <stem>.pcf.csv,
// <stem>.discrepancy.csv, <stem>.mindist.csv (those measured) and the manifest <stem>.measures.json, all through
// the run's OutputSet, so they appear together or not at all.
#pragma once

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "measures/measures.h"
#include "vk/context.h"

namespace stochspec {

struct MeasureOutputs {
  std::filesystem::path outDir;
  std::string stem, label;
  std::string originKey;      // "sampler" or "input", as in the spectrum manifests
  nlohmann::json origin;      // what the points are
  std::string originComment;  // the same in one CSV comment line
};

// Writes the files and returns the manifest. `device`: what ran the pair pass (null: the CPU twin).
nlohmann::json writeMeasureOutputs(const vk::DeviceInfo* device, const MeasureOutputs& out, const MeasuresResult& r);

}  // namespace stochspec
