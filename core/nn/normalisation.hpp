#pragma once
// Input normalisation and output scaling of a network, so that callers pass
// physical units in and get physical units out (docs/blob-format.md):
//   normalised_i = (physical_i - input_offset_i) · input_scale_i
//   physical_j   = y_j · output_scale_j + output_offset_j  (+ physical_in_j if residual)
// The float form keeps the blob's f32 values. The Fixed16 form holds them as
// integer multipliers computed once at load time, in integer arithmetic from
// the f32 bits, so neither loading nor inference needs double on the target.
#include "core/base/attributes.hpp"
#include <array>
#include <bit>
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

// A finite binary32 value as sign · significand · 2^exponent with the
// significand's top bit at bit 23 (subnormals normalised); integer-only, so
// loading a fixed-point blob needs no (soft) double arithmetic.
struct F32Parts {
  bool negative = false;
  std::int32_t significand = 0;  // [2^23, 2^24), or 0 for ±0
  int exponent = 0;              // value = ±significand · 2^exponent
};
constexpr bool decompose_f32(float v, F32Parts& out) {
  const std::uint32_t bits = std::bit_cast<std::uint32_t>(v);
  const int biased = static_cast<int>((bits >> 23) & 0xFFu);
  if (biased == 0xFF) return false;  // inf or NaN
  std::int32_t sig = static_cast<std::int32_t>(bits & 0x7FFFFFu);
  int exponent = biased - 150;
  if (biased == 0) {
    exponent = -149;
    while (sig != 0 && sig < (1 << 23)) {
      sig <<= 1;
      --exponent;
    }
  } else {
    sig |= 1 << 23;
  }
  out = F32Parts{(bits >> 31) != 0, sig, exponent};
  return true;
}

// Load time: the multiplier of the real factor r = scale · 2^exp2
// (docs/blob-format.md "Load time: offsets and multipliers"): r = f · 2^e with
// 0.5 <= |f| < 1, m = f · 2^31 (exact: f has <= 24 significant bits), s = 31 - e.
// False when |r| >= 2^30, which no Q16.16 or int16 result could represent, or
// when the factor rounds to a zero mantissa at the largest shift (62).
// Not inlined: one copy serves every network's loader (flash).
IMBRT_LOAD_TIME [[gnu::noinline]] constexpr bool make_multiplier(float scale, int exp2, QMultiplier& out) {
  F32Parts p;
  if (!decompose_f32(scale, p) || p.significand == 0) return false;
  // r = sig · 2^(exponent + exp2) with sig in [2^23, 2^24): f = sig / 2^24, e = exponent + exp2 + 24.
  const int e = p.exponent + exp2 + 24;
  std::int64_t mantissa = std::int64_t{p.significand} << 7;  // f · 2^31
  if (p.negative) mantissa = -mantissa;
  int shift = 31 - e;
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

// Load time: a physical offset in Q16.16, llround(v · 65536) (ties away from
// zero), in integers; false if not finite or outside (-32768, 32768).
IMBRT_LOAD_TIME [[gnu::noinline]] constexpr bool make_q16(float v, std::int32_t& out) {
  F32Parts p;
  if (!decompose_f32(v, p)) return false;
  const int e = p.exponent + kPhysicalFracBits;  // v · 2^16 = ±sig · 2^e
  std::int64_t magnitude = 0;
  if (e >= 0) {
    if (e > 7) return false;  // sig · 2^e >= 2^31: |v| >= 32768
    magnitude = std::int64_t{p.significand} << e;
  } else if (-e < 26) {
    magnitude = (std::int64_t{p.significand} + (std::int64_t{1} << (-e - 1))) >> -e;  // half away from zero
  }
  if (magnitude >= (std::int64_t{1} << 31)) return false;
  out = static_cast<std::int32_t>(p.negative ? -magnitude : magnitude);
  return true;
}

}  // namespace fx
}  // namespace imbrt
