#pragma once
// Fixed-point fully connected layer: the integer kernel behind
// DenseT<Fixed16, In, Out, Act>. Integer operations only (no FPU needed).
//
// Semantics (normative; docs/blob-format.md "Fixed-point semantics" says the same):
//  - x: int16 in Q(in_frac) (the previous layer's output_frac_bits, or the
//    network's input_frac_bits for layer 0); W: int16 in Q(w_frac), row-major
//    [out][in]; b: int32 in Q(in_frac + w_frac), the accumulator's format.
//  - acc = b + sum_i W[o][i]·x[i] in int32. Overflow is impossible because the
//    loader refuses any row with |b| + sum_i |W[o][i]|·32767 >= 2^31, and every
//    activation is saturated to [-32767, 32767] (never -32768).
//  - identity / ReLU layers: acc is rescaled to Q(out_frac) by a rounding
//    shift (add half, arithmetic shift; a left shift if out_frac > in_frac +
//    w_frac), saturated to [-32767, 32767], then ReLU is max(0, ·).
//  - tanh layers: acc is rescaled the same way to Q12 (range [-8, 8)),
//    saturated, mapped by tanh_q15 (Q12 -> Q15, error <= 2 LSB, see
//    tanh_q15.hpp), then rounding-shifted from Q15 to Q(out_frac). The fixed
//    Q12 pre-activation keeps tanh's useful input range independent of the
//    output format (tanh's output always fits Q15).
//
// Accuracy against float (tests/core/nn/test_fixed_point.cpp, FixedVsFloat): an
// error bound is derived there per input by first-order interval propagation
// along the exact forward pass: input rounding 2^-(f_in+1), each weight's and
// bias's actual rounding error times the activation it multiplies, each
// rescale's rounding 2^-(f+1), tanh_q15's 2 LSB scaled by sech^2 over the
// interval, ReLU units that are surely inactive pass no error. The test checks
// every one of 10,000 inputs against its bound. On the cart-pole actor (random
// weights, test quantizer) the worst bound is 0.018 action units (0.89 % of the
// action range [-1, 1]) and the worst measured error 8.5e-4 (0.043 %).
// The kernel is a plain int32 MAC loop over int16 rows: GCC vectorises it on
// x86 (vpdpwssd with AVX-512 VNNI); on cores with the DSP extension
// (Cortex-M4/M7) it uses SMLAD explicitly, two MACs per instruction.
#include <array>
#include <cstdint>
#include <cstring>
#if defined(__ARM_FEATURE_DSP)
#include <arm_acle.h>
#endif

#include "core/nn/activation.hpp"
#include "core/nn/fixed16.hpp"
#include "core/nn/tanh_q15.hpp"

namespace imbrt {

template <class Scalar, int In, int Out, Activation Act>
struct DenseT;

template <int In, int Out, Activation Act>
struct DenseT<Fixed16, In, Out, Act> {
  static_assert(In >= 1 && In <= 256 && Out >= 1 && Out <= 256, "blob format limits dims to 1..256");
  using Scalar = Fixed16;
  static constexpr int kIn = In;
  static constexpr int kOut = Out;
  static constexpr Activation kActivation = Act;
  using InVec = std::array<std::int16_t, In>;
  using OutVec = std::array<std::int16_t, Out>;

  // Q-format of the value the activation sees.
  static constexpr int pre_activation_frac(int out_frac) {
    return Act == Activation::tanh ? fx::kTanhInFracBits : out_frac;
  }

  // Rows are padded to a multiple of 4 inputs with zero weights: short odd
  // rows (the VE's 5 inputs) otherwise vectorise badly (measured 5x slower).
  static constexpr int kStride = (In + 3) / 4 * 4;

  alignas(64) std::array<std::int16_t, kStride * Out> weight{};  // [out][kStride], padding stays 0
  std::array<std::int32_t, Out> bias{};
  int acc_shift = 0;  // Q(in_frac + w_frac) -> pre-activation Q
  int act_shift = 0;  // tanh only: Q15 -> Q(out_frac)

  std::int16_t weight_at(int o, int i) const { return weight[o * kStride + i]; }
  void set_weight(int o, int i, std::int16_t w) { weight[o * kStride + i] = w; }

  // Formats must be in 0..15 (checked by the loader).
  void set_formats(int in_frac, int weight_frac, int out_frac) {
    acc_shift = in_frac + weight_frac - pre_activation_frac(out_frac);
    act_shift = fx::kTanhOutFracBits - out_frac;
  }

  void forward(const InVec& x, OutVec& y) const {
    if constexpr (kStride == In) {
      rows(x.data(), y);
    } else {
      std::array<std::int16_t, kStride> padded{};
      for (int i = 0; i < In; ++i) padded[i] = x[i];
      rows(padded.data(), y);
    }
  }

 private:
  // bias + sum row[i]·x[i] over kStride (a multiple of 4) int16 pairs. Exact:
  // the headroom rule bounds every partial sum, so the order does not matter.
  static std::int32_t dot(const std::int16_t* row, const std::int16_t* x, std::int32_t acc) {
#if defined(__ARM_FEATURE_DSP)
    // Cortex-M4/M7: SMLAD does two 16x16 MACs per instruction (GCC does not
    // emit it from the plain loop); unrolled because -O2 would not.
#pragma GCC unroll 8
    for (int i = 0; i < kStride; i += 2) {
      std::int32_t w2, x2;
      std::memcpy(&w2, row + i, sizeof w2);
      std::memcpy(&x2, x + i, sizeof x2);
      acc = __smlad(w2, x2, acc);
    }
#elif defined(__arm__)
    // Cortex-M3 and other cores without DSP: one MLA per MAC, unrolled.
#pragma GCC unroll 8
    for (int i = 0; i < kStride; ++i) acc += std::int32_t{row[i]} * std::int32_t{x[i]};
#else
    for (int i = 0; i < kStride; ++i) acc += std::int32_t{row[i]} * std::int32_t{x[i]};
#endif
    return acc;
  }

  void rows(const std::int16_t* x, OutVec& y) const {
    // Results go to a local first: stores into y could alias x (both int16),
    // which would force x to be reloaded after every row.
    // Two passes, MACs then requantisation, so each loop vectorises on its own.
    std::array<std::int32_t, Out> acc;
    for (int o = 0; o < Out; ++o) acc[o] = dot(weight.data() + o * kStride, x, bias[o]);
    OutVec result;
    for (int o = 0; o < Out; ++o) result[o] = activate(fx::rescale_to_16(acc[o], acc_shift));
    y = result;
  }

  std::int16_t activate(std::int16_t pre) const {
    if constexpr (Act == Activation::relu) {
      return pre > 0 ? pre : std::int16_t{0};
    } else if constexpr (Act == Activation::tanh) {
      return fx::saturate16(fx::rounding_shift(fx::tanh_q15(pre), act_shift));
    } else {
      return pre;
    }
  }
};

}  // namespace imbrt
