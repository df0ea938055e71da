#pragma once
// Integer tanh for the fixed-point path: input Q12 (x = v / 4096, range
// [-8, 8)), output Q15 (y = v / 32768, saturated to 32767).
//
// Method: tanh is odd, so work on |x|; linear interpolation in a table of
// tanh at the 513 knots k/64, k = 0..512 (1 KiB of int16, computed at compile
// time). Beyond x = 8 tanh differs from 1 by < 2.3e-7, below one Q15 step.
// Microcontrollers without the DSP extension (Cortex-M3) are the flash-tight
// ones: there the two knots a call are computed with integers instead
// (knot_q15, constant time), and a static_assert below proves they equal the
// table at every knot, so every core gives the same bits.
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

// Knot k (0..512) with integer operations only: e = exp(-k/32) as the product
// of exp(-2^j/32) over the set bits j of k (Q31, rounded each step), then
// round(32768·(1-e)/(1+e)) by a 16-step restoring division in 32 bits.
// Every step runs for every k (no data-dependent branch).
inline constexpr std::uint32_t kOneQ31 = 1u << 31;
constexpr std::array<std::uint32_t, 10> make_exp_factors() {
  std::array<std::uint32_t, 10> f{};
  for (int j = 0; j < 10; ++j) f[j] = static_cast<std::uint32_t>(exp_neg((1 << j) / 32.0) * kOneQ31 + 0.5);
  return f;
}
inline constexpr std::array<std::uint32_t, 10> kExpFactors = make_exp_factors();

constexpr std::int32_t knot_q15(std::uint32_t k) {
  std::uint64_t e = kOneQ31;
  for (int j = 0; j < 10; ++j) {
    const std::uint32_t take = 0u - ((k >> j) & 1u);  // all ones if bit j is set
    const std::uint32_t factor = (kExpFactors[j] & take) | (kOneQ31 & ~take);
    e = (e * factor + (1u << 30)) >> 31;
  }
  const auto e30 = static_cast<std::uint32_t>((e + 1) >> 1);
  const std::uint32_t den = (1u << 30) + e30;  // <= 2^31, so 2·remainder fits 32 bits
  std::uint32_t rem = (1u << 30) - e30;        // < den
  std::uint32_t quotient = 0;
  for (int i = 0; i < 16; ++i) {
    rem <<= 1;
    const std::uint32_t fits = 0u - static_cast<std::uint32_t>(rem >= den);
    rem -= den & fits;
    quotient = (quotient << 1) | (fits & 1u);
  }
  const auto y = static_cast<std::int32_t>((quotient + 1) >> 1);  // floor(2^16·num/den) -> rounded Q15
  return y > 32767 ? 32767 : y;
}

constexpr bool knots_match_table() {
  for (int k = 0; k < kTanhKnots; ++k)
    if (knot_q15(static_cast<std::uint32_t>(k)) != kTanhTable[k]) return false;
  return true;
}
static_assert(knots_match_table(), "the computed knots must be the table's, bit for bit");

#if defined(__arm__) && !defined(__ARM_FEATURE_DSP) && !defined(__linux__)
inline constexpr bool kTanhKnotsComputed = true;
#else
inline constexpr bool kTanhKnotsComputed = false;
#endif
// One out-of-line copy for both knots of a call (flash).
[[gnu::noinline]] constexpr std::int32_t computed_knot_q15(std::uint32_t k) { return knot_q15(k); }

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
  std::int32_t y0 = 0, y1 = 0;
  if constexpr (detail::kTanhKnotsComputed) {
    y0 = detail::computed_knot_q15(static_cast<std::uint32_t>(idx));
    y1 = detail::computed_knot_q15(static_cast<std::uint32_t>(idx + 1));
  } else {
    y0 = kTanhTable[idx];
    y1 = kTanhTable[idx + 1];
  }
  const std::int32_t dy = y1 - y0;
  const std::int32_t y = y0 + ((dy * frac + (1 << (kTanhKnotShift - 1))) >> kTanhKnotShift);
  return static_cast<std::int16_t>(x_q12 < 0 ? -y : y);
}

}  // namespace imbrt::fx
