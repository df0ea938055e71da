#pragma once
// Integer tanh for the fixed-point path: input Q12 (x = v / 4096, range
// [-8, 8)), output Q15 (y = v / 32768, saturated to 32767).
//
// Method: tanh is odd, so work on |x|; linear interpolation in a table of
// tanh at the 513 knots k/64, k = 0..512 (1 KiB of int16, computed at compile
// time). Beyond x = 8 tanh differs from 1 by < 2.3e-7, below one Q15 step.
//
// Error bound (documented contract, checked exhaustively over all 65,536
// inputs by tests/core/nn/test_fixed_point.cpp against std::tanh of the exact Q12
// input value): |tanh_q15(v)/32768 - tanh(v/4096)| <= 2 / 32768 (6.1e-5).
// Derivation: interpolation error <= h^2/8 · max|tanh''| = (1/64)^2/8 · 0.770
// = 2.35e-5 (0.77 LSB); knot rounding <= 0.5 LSB; interpolation rounding
// <= 0.5 LSB; total < 1.8 LSB, rounded up to 2 LSB.
#include <array>
#include <cstdint>

namespace imbrt::fx {

inline constexpr int kTanhInFracBits = 12;
inline constexpr int kTanhOutFracBits = 15;

namespace detail {

inline constexpr int kTanhKnotShift = 6;  // knot spacing 2^6 Q12 units = 1/64
inline constexpr int kTanhKnots = 513;    // 0 .. 8 inclusive

// exp(-z) for 0 <= z <= 16, compile-time only: Taylor series on z/256, then
// squared 8 times. Relative error ~1e-13, far below a Q15 step.
constexpr double exp_neg(double z) {
  const double y = z / 256.0;
  double term = 1.0, sum = 1.0;
  for (int n = 1; n < 16; ++n) {
    term *= -y / n;
    sum += term;
  }
  for (int i = 0; i < 8; ++i) sum *= sum;
  return sum;
}

constexpr std::array<std::int16_t, kTanhKnots> make_tanh_table() {
  std::array<std::int16_t, kTanhKnots> t{};
  for (int k = 0; k < kTanhKnots; ++k) {
    const double x = k / 64.0;
    const double e = exp_neg(2.0 * x);
    const double q = (1.0 - e) / (1.0 + e) * 32768.0 + 0.5;
    const int v = static_cast<int>(q);
    t[k] = static_cast<std::int16_t>(v > 32767 ? 32767 : v);
  }
  return t;
}

inline constexpr std::array<std::int16_t, kTanhKnots> kTanhTable = make_tanh_table();

}  // namespace detail

constexpr std::int16_t tanh_q15(std::int16_t x_q12) {
  using detail::kTanhKnotShift;
  using detail::kTanhTable;
  // The last two knots are both 32767 (asserted below), so interpolating in
  // the last interval gives the value at x = 8 too: |x| = 32768 is clamped
  // into it instead of a branch, and every input costs the same.
  static_assert(kTanhTable[detail::kTanhKnots - 2] == kTanhTable[detail::kTanhKnots - 1]);
  const std::int32_t magnitude = x_q12 < 0 ? -std::int32_t{x_q12} : std::int32_t{x_q12};
  const std::int32_t a = magnitude > 32767 ? 32767 : magnitude;
  const std::int32_t idx = a >> kTanhKnotShift;
  const std::int32_t frac = a & ((1 << kTanhKnotShift) - 1);
  const std::int32_t y0 = kTanhTable[idx];
  const std::int32_t dy = kTanhTable[idx + 1] - y0;
  const std::int32_t y = y0 + ((dy * frac + (1 << (kTanhKnotShift - 1))) >> kTanhKnotShift);
  return static_cast<std::int16_t>(x_q12 < 0 ? -y : y);
}

}  // namespace imbrt::fx
