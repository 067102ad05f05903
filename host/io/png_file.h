// 8-bit sRGB PNG output of linear radiance images (the renderer's figures).
#pragma once

#include <cstdint>
#include <filesystem>
#include <vector>

namespace stochspec {

// Linear radiance → 8-bit sRGB: clamped to [0, 1] (NaN is 0), the sRGB transfer curve, rounded.
std::uint8_t srgbByte(float linear);

// Writes `rgb` (3 linear floats per pixel, row-major, top row first) as an sRGB PNG, atomically; Error(Exit::output)
// when the file cannot be written.
void writePng(const std::filesystem::path& path, int width, int height, const std::vector<float>& rgb);

// Writes 8-bit RGB bytes as they are (e.g. a screenshot), atomically.
void writePngBytes(const std::filesystem::path& path, int width, int height, const std::vector<std::uint8_t>& rgb);

}  // namespace stochspec
