#pragma once
// The inputs of the Fixed16 golden vectors (with the firmware, which may not include tests/) (tests/data/golden_fixed16.csv):
// Q16.16 physical values from a fixed integer recurrence, so that every
// architecture derives the same inputs without floating point. Each vector
// is one forward_q16 of the example blob's actor (4 inputs) or VE (5).
#include <array>
#include <cstdint>

namespace imbrt::golden {

inline constexpr int kVectors = 32;  // per network

// Input j of vector v, in [-4, 4) Q16.16, with the last four vectors at the
// edges of the range (saturation inside the network).
constexpr std::int32_t input_q16(int v, int j) {
  if (v >= kVectors - 4) return ((v + j) % 2 == 0 ? 1 : -1) * (j + 1 + v - (kVectors - 4)) * (1 << 20);  // ±16·k
  std::uint32_t s = 2463534242u ^ static_cast<std::uint32_t>(v * 131 + j * 7919);
  for (int k = 0; k < 3; ++k) {  // xorshift32
    s ^= s << 13;
    s ^= s >> 17;
    s ^= s << 5;
  }
  return static_cast<std::int32_t>(s % (8u << 16)) - (4 << 16);
}

template <int N>
constexpr std::array<std::int32_t, N> inputs(int v) {
  std::array<std::int32_t, N> x{};
  for (int j = 0; j < N; ++j) x[j] = input_q16(v, j);
  return x;
}

}  // namespace imbrt::golden
