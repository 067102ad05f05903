// Rendered images: linear radiance as RGB float EXR (lossless), read back for cached references.
#pragma once

#include <filesystem>
#include <vector>

namespace stochspec {

// Linear radiance, row-major from the top row, three floats per pixel.
struct Image {
  int width = 0, height = 0;
  std::vector<float> rgb;
};

// Atomic; Error(Exit::output) when the file cannot be written.
void writeImageExr(const std::filesystem::path& path, const Image& image);
// Error(Exit::input) when the file is unreadable or has no R, G, B channels.
Image readImageExr(const std::filesystem::path& path);

}  // namespace stochspec
