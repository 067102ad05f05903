// SPIR-V modules compiled at build time (cmake/shaders.cmake) and linked into the binary.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <string_view>

namespace stochspec::vk {

struct EmbeddedShader {
  std::string_view name;  // file stem of the .comp source
  const std::uint32_t* words;
  std::size_t count;
};

std::span<const EmbeddedShader> embeddedShaders();

}  // namespace stochspec::vk
