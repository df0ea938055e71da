#pragma once
// The fixed-point number type: int16 values in a per-tensor power-of-two
// Q-format (value = int16 / 2^frac_bits), int32 accumulation. `Fixed16` is only
// a tag that selects the integer kernels; the helpers below are the integer
// building blocks they share. Everything here is integer-only so that the
// inference path runs on a microcontroller without an FPU.
#include <cstdint>
#include <limits>
#if defined(__ARM_FEATURE_DSP)
#include <arm_acle.h>
#endif

namespace imbrt {

struct Fixed16 {};

namespace fx {

inline constexpr int kMaxFracBits = 15;
// Physical values on the integer-only entry points are Q16.16.
inline constexpr int kPhysicalFracBits = 16;

// Activations saturate symmetrically to [-32767, 32767]: with -32768 excluded,
// |x| <= 32767 holds for every layer input, which is exactly what the load-time
// overflow rule |bias| + sum|w|·32767 < 2^31 assumes (docs/blob-format.md).
inline constexpr std::int16_t kQ16Max = 32767;

constexpr std::int16_t saturate16(std::int64_t v) {
  if (v > kQ16Max) return kQ16Max;
  if (v < -kQ16Max) return -kQ16Max;
  return static_cast<std::int16_t>(v);
}

// saturate16 of a 32-bit value: two compare-and-selects, no branch on ARM.
constexpr std::int16_t saturate16_i32(std::int32_t v) {
  v = v < -kQ16Max ? -kQ16Max : v;
  return static_cast<std::int16_t>(v > kQ16Max ? kQ16Max : v);
}

constexpr std::int32_t saturate32(std::int64_t v) {
  if (v > std::numeric_limits<std::int32_t>::max()) return std::numeric_limits<std::int32_t>::max();
  if (v < std::numeric_limits<std::int32_t>::min()) return std::numeric_limits<std::int32_t>::min();
  return static_cast<std::int32_t>(v);
}

// v / 2^shift rounded to nearest (add half, then arithmetic shift: ties go
// towards +infinity); a negative shift multiplies by 2^-shift. Done in 64 bits
// so the rounding addend can never overflow. |shift| must be <= 62.
constexpr std::int64_t rounding_shift(std::int64_t v, int shift) {
  if (shift > 0) return (v + (std::int64_t{1} << (shift - 1))) >> shift;
  return v * (std::int64_t{1} << -shift);
}

// Rescales an int32 accumulator to an int16 with rounding and saturation.
constexpr std::int16_t rescale_to_16(std::int32_t acc, int shift) {
  return saturate16(rounding_shift(acc, shift));
}

// rounding_shift(v, shift) in 32 bits for the kernels' hot loop, shift in
// 2..31: floor((floor(v / 2^(shift-1)) + 1) / 2) == floor((v + 2^(shift-1)) /
// 2^shift), and v >> (shift-1) <= 2^30 leaves room for the +1 (checked against
// rounding_shift in tests/core/test_fixed_point.cpp).
constexpr std::int32_t round_shift_fast(std::int32_t v, int shift) { return ((v >> (shift - 1)) + 1) >> 1; }

// A real multiplier r represented as mantissa · 2^-shift, mantissa in
// [2^30, 2^31) in magnitude: applying it is one 32×32→64 multiply and a
// rounding shift (the usual integer requantisation trick, cf. TFLM/CMSIS-NN).
struct QMultiplier {
  std::int32_t mantissa = 0;
  int shift = 0;  // all-zero default keeps never-loaded models in .bss
  constexpr std::int64_t apply(std::int32_t x) const {
    return rounding_shift(static_cast<std::int64_t>(x) * mantissa, shift);
  }
  // floor(x · mantissa / 2^(shift-1)): apply() is (that + 1) >> 1 for the
  // loader's shifts (1..62; the never-loaded 0 has mantissa 0, so any shift
  // gives 0), without the general rounding_shift's sign test and 64-bit addend.
  constexpr std::int64_t half_step(std::int32_t x) const {
    const std::int64_t p = static_cast<std::int64_t>(x) * mantissa;
    const int k = shift - 1;
    // A shift past the low word needs only the high one: a 32-bit shift on
    // 32-bit cores (which way is the blob's, the same every call); the mask
    // tells the compiler the other shift is below 32 (and maps the
    // never-loaded shift 0 to a defined one).
    if (k >= 32) return static_cast<std::int32_t>(p >> 32) >> (k - 32);
    return p >> (k & 31);
  }
};

// saturate16(q.apply(x)), cheaper: (t + 1) >> 1 leaves [-32767, 32767]
// exactly when t = q.half_step(x) leaves [-65535, 65534], so t is clamped
// there first, in 32 bits.
constexpr std::int16_t apply_saturate16(const QMultiplier& q, std::int32_t x) {
  const std::int64_t t = q.half_step(x);
  const std::int32_t c = t > 65534 ? 65534 : t < -65535 ? -65535 : static_cast<std::int32_t>(t);
  return static_cast<std::int16_t>((c + 1) >> 1);
}

// saturate32(int64(a) - b): one QSUB with the DSP extension.
inline std::int32_t sub_saturate32(std::int32_t a, std::int32_t b) {
#if defined(__ARM_FEATURE_DSP)
  return __qsub(a, b);
#else
  return saturate32(std::int64_t{a} - b);
#endif
}

}  // namespace fx
}  // namespace imbrt

namespace imbrt::fx {

// Float <-> Q16.16 conversion for the float entry point of a fixed-point
// model. Boundary only: the integer path itself never touches floats.
// v · 2^16 rounded to nearest, ties away from zero, exactly (every step below
// is exact in binary32; adding 0.5f instead would round twice); NaN → 0;
// |v| ≥ 32768 saturates symmetrically to ±(2^31 − 1).
constexpr std::int32_t q16_from_float(float v) {
  if (!(v == v)) return 0;  // NaN
  constexpr float kLimit = 32768.0f;
  if (v >= kLimit) return std::numeric_limits<std::int32_t>::max();
  if (v <= -kLimit) return -std::numeric_limits<std::int32_t>::max();
  const float scaled = v * 65536.0f;                         // exact: a power-of-two scale, |scaled| < 2^31
  const auto whole = static_cast<std::int32_t>(scaled);      // truncated toward zero
  const float fraction = scaled - static_cast<float>(whole);  // exact (Sterbenz), in (-1, 1)
  // 2·fraction is exact and in (-2, 2): truncated, it is +1 from 0.5 up, -1
  // from -0.5 down, else 0, which is the rounding step, without a branch
  // (constant time).
  return whole + static_cast<std::int32_t>(fraction * 2.0f);
}

constexpr float q16_to_float(std::int32_t v) { return static_cast<float>(v) * (1.0f / 65536.0f); }

}  // namespace imbrt::fx
