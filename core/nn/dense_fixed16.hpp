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
#include <array>
#include <cstdint>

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

  alignas(64) std::array<std::int16_t, In * Out> weight{};  // [out][in]
  std::array<std::int32_t, Out> bias{};
  int acc_shift = 0;  // Q(in_frac + w_frac) -> pre-activation Q
  int act_shift = 0;  // tanh only: Q15 -> Q(out_frac)

  // Formats must be in 0..15 (checked by the loader).
  void set_formats(int in_frac, int weight_frac, int out_frac) {
    acc_shift = in_frac + weight_frac - pre_activation_frac(out_frac);
    act_shift = fx::kTanhOutFracBits - out_frac;
  }

  void forward(const InVec& x, OutVec& y) const {
    for (int o = 0; o < Out; ++o) {
      const std::int16_t* row = weight.data() + o * In;
      std::int32_t acc = bias[o];
      for (int i = 0; i < In; ++i) acc += std::int32_t{row[i]} * std::int32_t{x[i]};
      y[o] = activate(fx::rescale_to_16(acc, acc_shift));
    }
  }

 private:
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
