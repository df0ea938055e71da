#pragma once
// Input normalisation and output scaling of a network, so that callers pass
// physical units in and get physical units out (docs/blob-format.md):
//   normalised_i = (physical_i - input_offset_i) · input_scale_i
//   physical_j   = y_j · output_scale_j + output_offset_j  (+ physical_in_j if residual)
// The float form keeps the blob's f32 values. The Fixed16 form holds them as
// integer multipliers computed once at load time, so inference on Q16.16
// physical values is integer-only.
#include <array>
#include <cmath>
#include <cstdint>

#include "core/nn/fixed16.hpp"

namespace imbrt {

template <class Scalar, int In, int Out>
struct NormalisationT;

template <int In, int Out>
struct NormalisationT<float, In, Out> {
  std::array<float, In> input_offset{};
  std::array<float, In> input_scale = filled<In>(1.0f);
  std::array<float, Out> output_scale = filled<Out>(1.0f);
  std::array<float, Out> output_offset{};

  template <int N>
  static constexpr std::array<float, N> filled(float v) {
    std::array<float, N> a{};
    for (auto& x : a) x = v;
    return a;
  }
};

template <int In, int Out>
struct NormalisationT<Fixed16, In, Out> {
  int input_frac_bits = 0;
  std::array<std::int32_t, In> input_offset_q16{};
  std::array<fx::QMultiplier, In> input_multiplier{};    // input_scale · 2^(input_frac - 16)
  std::array<fx::QMultiplier, Out> output_multiplier{};  // output_scale · 2^(16 - last out_frac)
  std::array<std::int32_t, Out> output_offset_q16{};
};

namespace fx {

// Load time only (uses floating point): r ≈ mantissa · 2^-shift. Returns
// false when |r| >= 2^30, which no Q16.16 or int16 result could represent, or
// when |r| < 2^-63, which would round to a zero multiplier.
inline bool make_multiplier(double r, QMultiplier& out) {
  if (!std::isfinite(r) || r == 0.0) return false;
  int exponent = 0;
  const double fraction = std::frexp(r, &exponent);  // r = fraction · 2^exponent, 0.5 <= |fraction| < 1
  long long mantissa = std::llround(fraction * 2147483648.0);
  if (mantissa == 2147483648LL) {
    mantissa = 1LL << 30;
    ++exponent;
  }
  int shift = 31 - exponent;
  if (shift < 1) return false;
  if (shift > 62) {  // tiny multiplier: give up mantissa bits; refuse if none remain
    mantissa = shift - 62 >= 32 ? 0 : rounding_shift(mantissa, shift - 62);
    shift = 62;
    if (mantissa == 0) return false;
  }
  out.mantissa = static_cast<std::int32_t>(mantissa);
  out.shift = shift;
  return true;
}

// Load time only: a physical offset in Q16.16; false if outside ±32768.
inline bool make_q16(double v, std::int32_t& out) {
  if (!std::isfinite(v) || v >= 32768.0 || v <= -32768.0) return false;
  out = static_cast<std::int32_t>(std::llround(v * 65536.0));
  return true;
}

}  // namespace fx
}  // namespace imbrt
