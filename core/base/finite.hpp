#pragma once
// std::isfinite by the bits: the exponent field is not all ones. The same
// answer for every float, in two integer instructions. Where floats are
// emulated (the Cortex-M3 has no FPU) std::isfinite is a libgcc comparison
// call or two; the control step asks it for every channel of every sample.
#include <bit>
#include <cstdint>

namespace imbrt {

constexpr bool is_finite(float x) {
  return (std::bit_cast<std::uint32_t>(x) & 0x7F800000u) != 0x7F800000u;
}

}  // namespace imbrt
