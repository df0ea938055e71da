#pragma once
// Branch-free choice for the constant-time control step (docs/embedded-cost.md,
// "Constant time"). `c ? a : b` with costly operands is often compiled as a
// branch around the work of the side not taken (GCC does on the Cortex-M4),
// so the step's instruction count would depend on the data. choose() takes
// both values, already computed, and picks one by its bits; the empty asm
// hides that the mask is all-zeros or all-ones, so the compiler cannot turn
// it back into a branch. The result is bit-identical to `c ? a : b`.
#include <array>
#include <bit>
#include <cstddef>
#include <cstdint>
#include <type_traits>

namespace imbrt {

constexpr std::uint32_t choose_bits(bool c, std::uint32_t if_true, std::uint32_t if_false) {
  std::uint32_t mask = 0u - static_cast<std::uint32_t>(c);
  if (!std::is_constant_evaluated()) asm("" : "+r"(mask));
  return (if_true & mask) | (if_false & ~mask);
}

constexpr float choose(bool c, float if_true, float if_false) {
  return std::bit_cast<float>(choose_bits(c, std::bit_cast<std::uint32_t>(if_true), std::bit_cast<std::uint32_t>(if_false)));
}

template <std::size_t N>
constexpr std::array<float, N> choose(bool c, const std::array<float, N>& if_true, const std::array<float, N>& if_false) {
  std::array<float, N> out{};
  for (std::size_t i = 0; i < N; ++i) out[i] = choose(c, if_true[i], if_false[i]);
  return out;
}

}  // namespace imbrt
