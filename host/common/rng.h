// CPU side of shaders/common/rng.glsl: the same counter-based hash, so CPU twins draw the same numbers.
#pragma once

#include <array>
#include <cstdint>

namespace stochspec {

std::array<std::uint32_t, 4> randomWords(std::uint32_t seed, std::uint32_t realization, std::uint32_t index,
                                         std::uint32_t block);

// (w + ½)·2⁻³²: a uniform number strictly inside (0, 1).
inline double openUnit(std::uint32_t w) { return (double(w) + 0.5) * 0x1p-32; }

}  // namespace stochspec
