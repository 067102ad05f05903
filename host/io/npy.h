// NumPy .npy files (format 1.0, little-endian float32, C order): how plots read spectral images without an
// EXR reader in Python.
#pragma once

#include <filesystem>
#include <vector>

namespace stochspec {

// `data` holds the product of `shape` values in C order; written atomically.
void writeNpyFloat32(const std::filesystem::path& path, const std::vector<float>& data, const std::vector<int>& shape);

}  // namespace stochspec
