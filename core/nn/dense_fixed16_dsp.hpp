#pragma once
// The Fixed16 MAC kernels for cores with the DSP extension (Cortex-M4/M7):
// two rows at a time, acc = bias + sum_i w[o][i]·x[i] with SMLAD (two 16×16
// MACs an instruction) on word pairs; each block of 8 inputs is one LDM of
// the inputs and one LDM of each row's 8 weights, so 8 inputs × 2 rows cost
// 3 loads and 8 SMLADs for 16 MACs. Inline assembly because GCC 12
// neither forms LDM nor emits SMLAD from a plain loop, and spills the loop
// state around such blocks. The sums are exact, so the bits equal the
// portable loop's whatever the order.
#include <cstdint>
#include <type_traits>

// One accumulator of a ReLU row pair to Q15: (acc >> (shift − 1) + 1) >> 1,
// saturated to [0, 32767]; r6 holds shift − 1 in its low byte (loop_word).
// Asm text, so both row kernels emit exactly the same instructions.
#define IMBRT_RELU_REQUANTISE(acc) \
  "asr " acc ", " acc ", r6\n\t"  \
  "add " acc ", " acc ", #1\n\t"  \
  "usat " acc ", #15, " acc ", asr #1\n\t"

namespace imbrt::dsp {

// Adds row a (at w) and row b (the next row, at w + Stride) times x, Stride
// int16 each (a multiple of 4), to acc_a and acc_b. w and x must be
// word-aligned (LDM, LDRD). Each row has its own pointer, so row b's block is
// one LDM too (3 loads and 8 SMLADs per 16 MACs); r7 is left alone (Thumb's
// frame pointer) and lr is one of the eight scratch registers, so the asm
// needs five free registers in any caller.
template <int Stride>
inline void mac_two_rows(const std::int16_t* w, const std::int16_t* x, std::int32_t& acc_a, std::int32_t& acc_b) {
  static_assert(Stride % 4 == 0, "rows are padded to a multiple of 4 inputs");
  std::int32_t a = acc_a, b = acc_b;
  const std::int16_t* wb = w + Stride;
#pragma GCC unroll 32
  for (int i = 0; i + 8 <= Stride; i += 8) {
    asm("ldmia %[x]!, {r4, r5, r6, r8}\n\t"
        "ldmia %[w]!, {r9, r10, r11, lr}\n\t"
        "smlad %[a], r9, r4, %[a]\n\t"
        "smlad %[a], r10, r5, %[a]\n\t"
        "smlad %[a], r11, r6, %[a]\n\t"
        "smlad %[a], lr, r8, %[a]\n\t"
        "ldmia %[wb]!, {r9, r10, r11, lr}\n\t"
        "smlad %[b], r9, r4, %[b]\n\t"
        "smlad %[b], r10, r5, %[b]\n\t"
        "smlad %[b], r11, r6, %[b]\n\t"
        "smlad %[b], lr, r8, %[b]"
        : [a] "+r"(a), [b] "+r"(b), [x] "+r"(x), [w] "+r"(w), [wb] "+r"(wb)
        :
        : "r4", "r5", "r6", "r8", "r9", "r10", "r11", "lr", "memory");
  }
  if constexpr (Stride % 8 == 4) {
    asm("ldrd r4, r5, [%[x]]\n\t"
        "ldrd r9, r10, [%[w]]\n\t"
        "smlad %[a], r9, r4, %[a]\n\t"
        "smlad %[a], r10, r5, %[a]\n\t"
        "ldrd r9, r10, [%[wb]]\n\t"
        "smlad %[b], r9, r4, %[b]\n\t"
        "smlad %[b], r10, r5, %[b]"
        : [a] "+r"(a), [b] "+r"(b)
        : [x] "r"(x), [w] "r"(w), [wb] "r"(wb)
        : "r4", "r5", "r9", "r10", "memory");
  }
  acc_a = a;
  acc_b = b;
}

// One row: the same blocks, one LDM of weights per 8 inputs.
template <int Stride>
inline std::int32_t mac_row(const std::int16_t* w, const std::int16_t* x, std::int32_t acc) {
  static_assert(Stride % 4 == 0, "rows are padded to a multiple of 4 inputs");
#pragma GCC unroll 32
  for (int i = 0; i + 8 <= Stride; i += 8) {
    asm("ldmia %[x]!, {r4, r5, r6, r8}\n\t"
        "ldmia %[w]!, {r9, r10, r11, r12}\n\t"
        "smlad %[a], r9, r4, %[a]\n\t"
        "smlad %[a], r10, r5, %[a]\n\t"
        "smlad %[a], r11, r6, %[a]\n\t"
        "smlad %[a], r12, r8, %[a]"
        : [a] "+r"(acc), [x] "+r"(x), [w] "+r"(w)
        :
        : "r4", "r5", "r6", "r8", "r9", "r10", "r11", "r12", "memory");
  }
  if constexpr (Stride % 8 == 4) {
    std::uint32_t x0, x1, w0, w1;
    asm("ldrd %[x0], %[x1], [%[x]]\n\t"
        "ldrd %[w0], %[w1], [%[w]]\n\t"
        "smlad %[a], %[w0], %[x0], %[a]\n\t"
        "smlad %[a], %[w1], %[x1], %[a]"
        : [a] "+r"(acc), [x0] "=&r"(x0), [x1] "=&r"(x1), [w0] "=&r"(w0), [w1] "=&r"(w1)
        : [x] "r"(x), [w] "r"(w)
        : "memory");
  }
  return acc;
}

// ReLU layers, fused: the MACs, then per row the requantisation of
// dense_fixed16.hpp's fast form, ((acc >> (shift - 1)) + 1) >> 1 clamped to
// [0, 32767] (USAT #15 with its built-in ASR #1), and the store, all in one
// loop that keeps the accumulators in registers. `shift_m1` is the layer's
// acc_shift - 1 (>= 1); the loop counter shares its register (ASR by register
// reads only the bottom byte), which frees a register for the inputs.
inline constexpr std::uint32_t loop_word(int pairs, std::uint32_t shift_m1) {
  return (static_cast<std::uint32_t>(pairs - 1) << 8) | shift_m1;
}

// Long rows (Stride >= 8): rows o and o + Out/2 share each LDM of 8 inputs
// (3 loads and 8 SMLADs per 16 MACs), the pointers walk both halves of the
// matrix without adjustment; the input, bias and output pointers and the
// counter live on the stack (one LDM rewinds x and reloads the rest) while all
// 13 free registers serve the MACs. Out/2 pairs; an odd
// last row is the caller's. x (Stride int16, word-aligned) must not alias y.
// Relu false: y is int32, the accumulators unchanged (other activations
// finish in C++; shift_m1 is then unused).
template <int Stride, int Out, bool Relu = true>
[[gnu::noinline]] void relu_rows_long(const std::int16_t* w, const std::int32_t* bias, const std::int16_t* x,
                                      std::conditional_t<Relu, std::int16_t, std::int32_t>* y, std::uint32_t shift_m1) {
  static_assert(Stride % 4 == 0 && Stride >= 8 && Out >= 2, "long rows, at least one pair");
  constexpr int kPairs = Out / 2;
  register const std::int16_t* xp asm("r0") = x;
  register const std::int16_t* wa asm("r1") = w;
  register const std::int16_t* wb asm("r2") = w + kPairs * Stride;
  register std::int32_t a asm("r3") = bias[0];
  register std::int32_t b asm("r12") = bias[kPairs];
  register const std::int32_t* bp asm("r4") = bias + 1;
  register decltype(y) yp asm("r5") = y;
  register std::uint32_t loop asm("r6") = loop_word(kPairs, shift_m1);
  asm volatile(
      "push {r0, r4, r5, r6}\n"
      "1:\n\t"
      ".rept %c[blocks]\n\t"
      "ldmia r0!, {r4, r5, r6, r8}\n\t"
      "ldmia r1!, {r9, r10, r11, lr}\n\t"
      "smlad r3, r9, r4, r3\n\t"
      "smlad r3, r10, r5, r3\n\t"
      "smlad r3, r11, r6, r3\n\t"
      "smlad r3, lr, r8, r3\n\t"
      "ldmia r2!, {r9, r10, r11, lr}\n\t"
      "smlad r12, r9, r4, r12\n\t"
      "smlad r12, r10, r5, r12\n\t"
      "smlad r12, r11, r6, r12\n\t"
      "smlad r12, lr, r8, r12\n\t"
      ".endr\n\t"
      ".if %c[tail]\n\t"
      "ldrd r4, r5, [r0], #8\n\t"
      "ldrd r9, r10, [r1], #8\n\t"
      "smlad r3, r9, r4, r3\n\t"
      "smlad r3, r10, r5, r3\n\t"
      "ldrd r9, r10, [r2], #8\n\t"
      "smlad r12, r9, r4, r12\n\t"
      "smlad r12, r10, r5, r12\n\t"
      ".endif\n\t"
      "ldm sp, {r0, r4, r5, r6}\n\t"
      ".if %c[relu]\n\t"
      IMBRT_RELU_REQUANTISE("r3")
      IMBRT_RELU_REQUANTISE("r12")
      "strh r12, [r5, %[y_half]]\n\t"
      "strh r3, [r5], #2\n\t"
      ".else\n\t"
      "str r12, [r5, %[b_half]]\n\t"
      "str r3, [r5], #4\n\t"
      ".endif\n\t"
      "subs r6, r6, #256\n\t"
      "itt pl\n\t"
      "ldrpl r12, [r4, %[b_half]]\n\t"
      "ldrpl r3, [r4], #4\n\t"
      "stm sp, {r0, r4, r5, r6}\n\t"
      "bpl 1b\n\t"
      "add sp, sp, #16"
      : "+r"(xp), "+r"(wa), "+r"(wb), "+r"(a), "+r"(b), "+r"(bp), "+r"(yp), "+r"(loop)
      : [blocks] "i"(Stride / 8), [tail] "i"(Stride % 8 == 4 ? 1 : 0),
        [y_half] "i"(kPairs * 2), [b_half] "i"(kPairs * 4), [relu] "i"(Relu ? 1 : 0)
      : "r8", "r9", "r10", "r11", "lr", "cc", "memory");
}

// Short rows (Stride 4 with In <= 4, Stride 8 with In <= 6): the Words words
// that hold inputs stay in registers for every row (the rest of a row is zero
// padding, so it is not multiplied); rows o and o + 1 a pair, two pairs a
// loop pass when they divide Out. Out even.
template <int Stride, int Words, int Out>
[[gnu::noinline]] void relu_rows_short(const std::int16_t* w, const std::int32_t* bias, const std::uint32_t (&xw)[3],
                                       std::int16_t* y, std::uint32_t shift_m1) {
  static_assert((Stride == 4 && Words <= 2) || (Stride == 8 && Words <= 3), "inputs in at most 3 registers");
  static_assert(Words >= 1 && Out % 2 == 0, "whole pairs");
  register std::int16_t* yp asm("r0") = y;
  register const std::int16_t* wp asm("r1") = w;
  register const std::int32_t* bp asm("r2") = bias;
  register std::uint32_t x0 asm("r4") = xw[0];
  register std::uint32_t x1 asm("r5") = xw[1];
  register std::uint32_t x2 asm("lr") = xw[2];
  constexpr int kUnroll = Out % 4 == 0 ? 2 : 1;  // pairs a loop pass
  register std::uint32_t loop asm("r6") = loop_word(Out / 2 / kUnroll, shift_m1);
  asm volatile(
      "1:\n\t"
      ".rept %c[unroll]\n\t"
      "ldrd r3, r12, [r2], #8\n\t"
      "ldmia r1!, {r8, r9, r10, r11}\n\t"
      ".if %c[stride] == 4\n\t"
      "smlad r3, r8, r4, r3\n\t"
      "smlad r12, r10, r4, r12\n\t"
      ".if %c[words] > 1\n\t"
      "smlad r3, r9, r5, r3\n\t"
      "smlad r12, r11, r5, r12\n\t"
      ".endif\n\t"
      ".else\n\t"
      "smlad r3, r8, r4, r3\n\t"
      ".if %c[words] > 1\n\t"
      "smlad r3, r9, r5, r3\n\t"
      ".endif\n\t"
      ".if %c[words] > 2\n\t"
      "smlad r3, r10, lr, r3\n\t"
      ".endif\n\t"
      "ldmia r1!, {r8, r9, r10, r11}\n\t"
      "smlad r12, r8, r4, r12\n\t"
      ".if %c[words] > 1\n\t"
      "smlad r12, r9, r5, r12\n\t"
      ".endif\n\t"
      ".if %c[words] > 2\n\t"
      "smlad r12, r10, lr, r12\n\t"
      ".endif\n\t"
      ".endif\n\t"
      IMBRT_RELU_REQUANTISE("r3")
      IMBRT_RELU_REQUANTISE("r12")
      "strh r3, [r0], #2\n\t"
      "strh r12, [r0], #2\n\t"
      ".endr\n\t"
      "subs r6, r6, #256\n\t"
      "bpl 1b"
      : "+r"(yp), "+r"(wp), "+r"(bp), "+r"(loop)
      : "r"(x0), "r"(x1), "r"(x2), [stride] "i"(Stride), [words] "i"(Words), [unroll] "i"(kUnroll)
      : "r3", "r8", "r9", "r10", "r11", "r12", "cc", "memory");
}

}  // namespace imbrt::dsp
