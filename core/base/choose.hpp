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

//
// On Thumb-2 (the Cortex-M targets) the pick is one conditional move in an
// IT block, which executes (as a no-op when the condition fails) whatever
// the data: the same instructions as the mask, in less code, and for floats
// on an FPU without a trip through the core registers.
constexpr std::uint32_t choose_bits(bool c, std::uint32_t if_true, std::uint32_t if_false) {
#if defined(__thumb2__)
  if (!std::is_constant_evaluated()) {
    std::uint32_t out = if_false;
    asm("cmp %[c], #0\n\tit ne\n\tmovne %[out], %[t]"
        : [out] "+r"(out)
        : [c] "r"(static_cast<std::uint32_t>(c)), [t] "r"(if_true)
        : "cc");
    return out;
  }
#endif
  std::uint32_t mask = 0u - static_cast<std::uint32_t>(c);
  if (!std::is_constant_evaluated()) asm("" : "+r"(mask));
  return (if_true & mask) | (if_false & ~mask);
}

constexpr float choose(bool c, float if_true, float if_false) {
#if defined(__thumb2__) && defined(__ARM_FP)
  if (!std::is_constant_evaluated()) {
    float out = if_false;
    asm("cmp %[c], #0\n\tit ne\n\tvmovne.f32 %[out], %[t]"
        : [out] "+t"(out)
        : [c] "r"(static_cast<std::uint32_t>(c)), [t] "t"(if_true)
        : "cc");
    return out;
  }
#endif
  return std::bit_cast<float>(choose_bits(c, std::bit_cast<std::uint32_t>(if_true), std::bit_cast<std::uint32_t>(if_false)));
}

template <std::size_t N>
constexpr std::array<float, N> choose(bool c, const std::array<float, N>& if_true, const std::array<float, N>& if_false) {
  std::array<float, N> out{};
  for (std::size_t i = 0; i < N; ++i) out[i] = choose(c, if_true[i], if_false[i]);
  return out;
}

// One of two objects by reference, picked by index rather than by a branch
// or a copy (the same bits as `c ? if_true : if_false`).
template <class T>
constexpr const T& choose_ref(bool c, const T& if_true, const T& if_false) {
  const T* const both[2] = {&if_false, &if_true};
  std::uint32_t index = static_cast<std::uint32_t>(c);
  if (!std::is_constant_evaluated()) asm("" : "+r"(index));
  return *both[index];
}

}  // namespace imbrt
