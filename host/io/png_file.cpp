#include "io/png_file.h"

#include <png.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <string>

#include "common/error.h"
#include "io/atomic_file.h"

namespace stochspec {

std::uint8_t srgbByte(float linear) {
  if (!(linear > 0)) return 0;  // also NaN
  const double c = std::min(double(linear), 1.0);
  const double v = c <= 0.0031308 ? 12.92 * c : 1.055 * std::pow(c, 1 / 2.4) - 0.055;
  return std::uint8_t(std::lround(255 * v));
}

void writePng(const std::filesystem::path& path, int width, int height, const std::vector<float>& rgb) {
  if (width < 1 || height < 1 || rgb.size() != std::size_t(width) * std::size_t(height) * 3)
    throw Error(Exit::internal, "writePng: the image size does not match the data");
  std::vector<std::uint8_t> bytes(rgb.size());
  for (std::size_t i = 0; i < rgb.size(); ++i) bytes[i] = srgbByte(rgb[i]);
  writePngBytes(path, width, height, bytes);
}

void writePngBytes(const std::filesystem::path& path, int width, int height, const std::vector<std::uint8_t>& bytes) {
  if (width < 1 || height < 1 || bytes.size() != std::size_t(width) * std::size_t(height) * 3)
    throw Error(Exit::internal, "writePngBytes: the image size does not match the data");
  AtomicFile file(path);
  // The simplified API reports errors in image.message (and frees its state) instead of a longjmp past C++ frames.
  png_image image;
  std::memset(&image, 0, sizeof image);
  image.version = PNG_IMAGE_VERSION;
  image.width = png_uint_32(width);
  image.height = png_uint_32(height);
  image.format = PNG_FORMAT_RGB;
  if (!png_image_write_to_file(&image, file.tempPath().c_str(), 0, bytes.data(), png_int_32(3 * width), nullptr))
    throw Error(Exit::output, "cannot write " + path.string() + ": " + image.message);
  file.commit();
}

}  // namespace stochspec
