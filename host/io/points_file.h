// Point-set files. UTK text: one "x y" line per point, a line "#" between realizations.
#pragma once

#include <filesystem>

#include "samplers/point_set.h"

namespace stochspec {

// Full precision: each coordinate printed so that it parses back to exactly u·2⁻³² (%.17g).
void writeUtkText(const std::filesystem::path& path, const PointSet& points);

}  // namespace stochspec
