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
// Kernels: a plain int32 MAC loop over int16 rows (GCC vectorises it on x86,
// vpdpwssd with AVX-512 VNNI); on cores with the DSP extension (Cortex-M4/M7)
// dense_fixed16_dsp.hpp, SMLAD on word pairs, two rows sharing each input
// load, ReLU layers fused with their requantisation. Integer sums are exact and cannot overflow (headroom rule above), so
// both give the same bits in any order; tests/embedded/test_golden_vectors.cpp
// checks the outputs on every architecture against one committed file.
#include "core/base/attributes.hpp"
#include <array>
#include <cstdint>
#include <cstring>

#include "core/nn/activation.hpp"
#include "core/nn/fixed16.hpp"
#include "core/nn/tanh_q15.hpp"
#if defined(__ARM_FEATURE_DSP)
#include "core/nn/dense_fixed16_dsp.hpp"
#endif
#if defined(__ARM_FEATURE_SAT)
#include <arm_acle.h>
#endif

namespace imbrt {

template <class Scalar, int In, int Out, Activation Act>
struct DenseT;

namespace fx {
// The semantics above with shapes as arguments: bias + sum over the `in`
// inputs of each row (the padding weights are zero), then requantisation and
// activation of every accumulator. Reference-speed; one copy for all layers.
IMBRT_LOAD_TIME [[gnu::noinline]] inline void accumulate_rows(const std::int16_t* w, const std::int32_t* bias, const std::int16_t* x,
                                              int in, int stride, int out, std::int32_t* acc) {
  for (int o = 0; o < out; ++o) {
    std::int32_t a = bias[o];
    for (int i = 0; i < in; ++i) a += std::int32_t{w[o * stride + i]} * std::int32_t{x[i]};
    acc[o] = a;
  }
}
IMBRT_LOAD_TIME [[gnu::noinline]] inline void finish_rows(const std::int32_t* acc, int out, Activation act, int acc_shift,
                                          int act_shift, std::int16_t* y) {
  for (int o = 0; o < out; ++o) {
    const std::int16_t pre = rescale_to_16(acc[o], acc_shift);
    if (act == Activation::relu) {
      y[o] = pre > 0 ? pre : std::int16_t{0};
    } else if (act == Activation::tanh) {
      y[o] = saturate16(rounding_shift(tanh_q15(pre), act_shift));
    } else {
      y[o] = pre;
    }
  }
}

#if defined(__arm__) && !defined(__ARM_FEATURE_DSP) && !defined(__linux__)
// Microcontrollers without DSP (Cortex-M3): one copy of the MAC loop for
// every layer (flash), one MLA per MAC, eight a pass. Checked at load: rows
// are padded to a multiple of 4 (fixed16_row_stride), so a row is blocks of
// 8 and at most one block of 4.
[[gnu::noinline]] inline void accumulate_rows_mla(const std::int16_t* w, const std::int32_t* bias, const std::int16_t* x,
                                                  int stride, int out, std::int32_t* acc) {
  for (int o = 0; o < out; ++o, w += stride) {
    std::int32_t a = bias[o];
    int i = 0;
    for (; i + 8 <= stride; i += 8) {
#pragma GCC unroll 8
      for (int k = 0; k < 8; ++k) a += std::int32_t{w[i + k]} * std::int32_t{x[i + k]};
    }
    if (i < stride) {
#pragma GCC unroll 4
      for (int k = 0; k < 4; ++k) a += std::int32_t{w[i + k]} * std::int32_t{x[i + k]};
    }
    acc[o] = a;
  }
}
#endif

// Rows are padded to a multiple of 4 inputs with zero weights: short odd
// rows (the VE's 5 inputs) otherwise vectorise badly (measured 5x slower),
// and the DSP kernel reads blocks of 4. A v2 blob stores rows the same way
// (blob::weight_row_stride; the loader checks the two agree).
constexpr int fixed16_row_stride(int in) { return (in + 3) / 4 * 4; }
}  // namespace fx

// The weights of a Fixed16 layer inside the object (copied in by the loader).
template <int In, int Out>
struct OwnedFixed16Weights {
  static constexpr bool kInPlace = false;
  static constexpr int kStride = fx::fixed16_row_stride(In);
  alignas(64) std::array<std::int16_t, kStride * Out> weight{};  // [out][kStride], padding stays 0
  std::array<std::int32_t, Out> bias{};

  const std::int16_t* weight_data() const { return weight.data(); }
  const std::int32_t* bias_data() const { return bias.data(); }
  std::int16_t weight_at(int o, int i) const { return weight[o * kStride + i]; }
  void set_weight(int o, int i, std::int16_t w) { weight[o * kStride + i] = w; }
};

// The weights of a Fixed16 layer read in place from a validated v2 blob
// (load_network.hpp binds them): [out][kStride] int16, word-aligned, zero
// row padding; int32 biases. The blob must outlive the layer.
template <int In, int Out>
struct BlobFixed16Weights {
  static constexpr bool kInPlace = true;
  static constexpr int kStride = fx::fixed16_row_stride(In);
  const std::int16_t* weight = nullptr;
  const std::int32_t* bias = nullptr;

  const std::int16_t* weight_data() const { return weight; }
  const std::int32_t* bias_data() const { return bias; }
  std::int16_t weight_at(int o, int i) const { return weight[o * kStride + i]; }
  void bind(const std::int16_t* w, const std::int32_t* b) {
    weight = w;
    bias = b;
  }
};

// One kernel over either storage.
template <int In, int Out, Activation Act, class Weights>
struct DenseFixed16 : Weights {
  static_assert(In >= 1 && In <= 256 && Out >= 1 && Out <= 256, "blob format limits dims to 1..256");
  using Scalar = Fixed16;
  static constexpr int kIn = In;
  static constexpr int kOut = Out;
  static constexpr Activation kActivation = Act;
  using InVec = std::array<std::int16_t, In>;
  using OutVec = std::array<std::int16_t, Out>;
  using Weights::kStride;

  // Q-format of the value the activation sees.
  static constexpr int pre_activation_frac(int out_frac) {
    return Act == Activation::tanh ? fx::kTanhInFracBits : out_frac;
  }

  int acc_shift = 0;  // Q(in_frac + w_frac) -> pre-activation Q
  int act_shift = 0;  // tanh only: Q15 -> Q(out_frac)

  // Formats must be in 0..15 (checked by the loader).
  void set_formats(int in_frac, int weight_frac, int out_frac) {
    acc_shift = in_frac + weight_frac - pre_activation_frac(out_frac);
    act_shift = fx::kTanhOutFracBits - out_frac;
  }

  void forward(const InVec& x, OutVec& y) const {
    // The fast requantisation needs shift >= 2 (the usual case); chosen once a call.
#if defined(__ARM_FEATURE_DSP)
    if (acc_shift >= 2) {
      forward_dsp(x, y);
    } else {
      // Rare formats: the documented semantics in one copy for every layer
      // (flash), the same bits. Every input is read before y is written.
      std::array<std::int32_t, Out> acc;
      fx::accumulate_rows(this->weight_data(), this->bias_data(), x.data(), In, kStride, Out, acc.data());
      fx::finish_rows(acc.data(), Out, Act, acc_shift, act_shift, y.data());
    }
#elif defined(__arm__) && !defined(__linux__)
    // Microcontrollers without DSP: the shared MAC loop, then the fast
    // requantisation, or for rare formats the shared reference one.
    std::array<std::int32_t, Out> acc;
    if constexpr (kStride == In) {
      fx::accumulate_rows_mla(this->weight_data(), this->bias_data(), x.data(), kStride, Out, acc.data());
    } else {
      std::array<std::int16_t, kStride> padded{};
      for (int i = 0; i < In; ++i) padded[i] = x[i];
      fx::accumulate_rows_mla(this->weight_data(), this->bias_data(), padded.data(), kStride, Out, acc.data());
    }
    // Every input was read above, so y may alias x.
    if (acc_shift >= 2) {
      for (int o = 0; o < Out; ++o) y[o] = finish<true>(acc[o]);
    } else {
      fx::finish_rows(acc.data(), Out, Act, acc_shift, act_shift, y.data());
    }
#else
    if (acc_shift >= 2) {
      forward_with<true>(x, y);
    } else {
      forward_with<false>(x, y);
    }
#endif
  }

 private:
#if defined(__ARM_FEATURE_DSP)
  // Words of the inputs that a row's weights can meet (the rest is padding).
  static constexpr int kInputWords = (In + 1) / 2;
  static constexpr bool kShortRelu =
      Act == Activation::relu && Out % 2 == 0 && ((kStride == 4) || (kStride == 8 && kInputWords <= 3));

  void forward_dsp(const InVec& x, OutVec& y) const {
    const std::int16_t* const wts = this->weight_data();
    const std::int32_t* const biases = this->bias_data();
    const auto shift_m1 = static_cast<std::uint32_t>(acc_shift - 1);
    if constexpr (kShortRelu) {
      // Input pairs as words (little-endian), zero past the inputs; they stay
      // in registers, so y may alias x.
      std::uint32_t xw[3] = {0, 0, 0};
      std::memcpy(xw, x.data(), sizeof(std::int16_t) * In);
      dsp::relu_rows_short<kStride, kInputWords, Out>(wts, biases, xw, y.data(), shift_m1);
    } else {
      // LDM/LDRD want word-aligned, padded inputs, and a copy when y is x
      // (outputs are written while inputs are still read).
      alignas(8) std::array<std::int16_t, kStride> xs;  // filled only when used: no memset a call
      const std::int16_t* xp = x.data();
      if (kStride != In || reinterpret_cast<std::uintptr_t>(xp) % 4 != 0 ||
          static_cast<const void*>(xp) == static_cast<const void*>(y.data())) {
        for (int i = 0; i < In; ++i) xs[i] = x[i];
        for (int i = In; i < kStride; ++i) xs[i] = 0;
        xp = xs.data();
      }
      int o = 0;
      if constexpr (Act == Activation::relu && Out >= 2 && kStride >= 8) {
        dsp::relu_rows_long<kStride, Out>(wts, biases, xp, y.data(), shift_m1);
        o = Out / 2 * 2;
      } else if constexpr (Out >= 2 && kStride >= 8) {
        std::array<std::int32_t, Out / 2 * 2> acc;
        dsp::relu_rows_long<kStride, Out, false>(wts, biases, xp, acc.data(), shift_m1);
        for (; o < Out / 2 * 2; ++o) y[o] = finish<true>(acc[o]);
      } else {
        for (; o + 2 <= Out; o += 2) {
          std::int32_t a = biases[o], b = biases[o + 1];
          dsp::mac_two_rows<kStride>(wts + o * kStride, xp, a, b);
          y[o] = finish<true>(a);
          y[o + 1] = finish<true>(b);
        }
      }
      if constexpr (Out % 2 == 1) y[o] = finish<true>(dsp::mac_row<kStride>(wts + o * kStride, xp, biases[o]));
    }
  }
#endif

  template <bool Fast>
  void forward_with(const InVec& x, OutVec& y) const {
    const std::int16_t* const wts = this->weight_data();
    const std::int32_t* const biases = this->bias_data();
    std::array<std::int32_t, Out> acc;
    if constexpr (kStride == In) {
      accumulate(wts, biases, x.data(), acc);
    } else {
      std::array<std::int16_t, kStride> padded{};
      for (int i = 0; i < In; ++i) padded[i] = x[i];
      accumulate(wts, biases, padded.data(), acc);
    }
    // Every input was read above, so y may alias x.
    for (int o = 0; o < Out; ++o) y[o] = finish<Fast>(acc[o]);
  }

  // Requantisation and activation of one accumulator. The fast form is
  // bit-identical to rescale_to_16 + activate (fx::round_shift_fast).
  template <bool Fast>
  std::int16_t finish(std::int32_t acc) const {
    if constexpr (!Fast) {
      return activate(fx::rescale_to_16(acc, acc_shift));
    } else if constexpr (Act == Activation::relu) {
      // max(0, saturate16(r)) == clamp(r, 0, 32767) == USAT #15
      const std::int32_t r = fx::round_shift_fast(acc, acc_shift);
#if defined(__ARM_FEATURE_SAT)
      return static_cast<std::int16_t>(__usat(r, 15));
#else
      return static_cast<std::int16_t>(r < 0 ? 0 : r > fx::kQ16Max ? fx::kQ16Max : r);
#endif
    } else {
      return activate(fx::saturate16_i32(fx::round_shift_fast(acc, acc_shift)));
    }
  }

  // Portable: bias + sum row[i]·x[i] over kStride int16 pairs per row.
  static void accumulate(const std::int16_t* wts, const std::int32_t* biases, const std::int16_t* x,
                         std::array<std::int32_t, Out>& acc) {
    for (int o = 0; o < Out; ++o) {
      const std::int16_t* row = wts + o * kStride;
      std::int32_t a = biases[o];
      for (int i = 0; i < kStride; ++i) a += std::int32_t{row[i]} * std::int32_t{x[i]};
      acc[o] = a;
    }
  }

  std::int16_t activate(std::int16_t pre) const {
    if constexpr (Act == Activation::relu) {
      return pre > 0 ? pre : std::int16_t{0};
    } else if constexpr (Act == Activation::tanh) {
#if defined(__arm__)
      // act_shift is 0..15 and |tanh_q15| <= 32767: rounding_shift in 32
      // bits, without its sign test ((1 << 0) >> 1 is 0), cannot leave int16.
      const std::int32_t t = fx::tanh_q15(pre);
      return fx::saturate16_i32((t + ((1 << act_shift) >> 1)) >> act_shift);
#else
      return fx::saturate16(fx::rounding_shift(fx::tanh_q15(pre), act_shift));  // measured faster on x86
#endif
    } else {
      return pre;
    }
  }
};

template <int In, int Out, Activation Act>
struct DenseT<Fixed16, In, Out, Act> : DenseFixed16<In, Out, Act, OwnedFixed16Weights<In, Out>> {};

}  // namespace imbrt
