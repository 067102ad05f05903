// Writers for one spectrum run: <stem>.exr, <stem>.radial.csv (the JSON manifest is written by the caller).
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "spectrum/stats.h"

namespace stochspec {

// Float EXR (ZIP compression), K×K, channels mean.re, mean.im, amplitude, periodogram, variance.
void writeSpectrumExr(const std::filesystem::path& path, const SpectrumStats& stats);

// Reads back the channels written by writeSpectrumExr (used by tests and `analyze` round trips).
SpectrumStats readSpectrumExr(const std::filesystem::path& path);

// A column appended to a radial CSV after the standard ones, one value per row (e.g. a theory curve).
struct CsvColumn {
  std::string name;
  std::vector<double> values;
};

// '#'-prefixed comment lines (one per element of `comments`), then
// radius,count,periodogram,amplitude,variance,anisotropy_db[,extra…] — full precision.
void writeRadialCsv(const std::filesystem::path& path, const std::vector<RadialRow>& rows,
                    const std::vector<std::string>& comments, const std::vector<CsvColumn>& extra = {});

}  // namespace stochspec
