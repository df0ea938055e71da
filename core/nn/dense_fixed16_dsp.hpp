#pragma once
// The Fixed16 MAC kernel for cores with the DSP extension (Cortex-M4/M7):
// two rows at a time, acc = bias + sum_i w[o][i]·x[i] with SMLAD (two 16×16
// MACs an instruction) on word pairs; each block of 8 inputs is one LDM of
// the inputs and one LDM of each row's 8 weights, so 8 inputs × 2 rows cost
// 3 loads and 8 SMLADs for 16 MACs. Inline assembly because GCC 12
// neither forms LDM nor emits SMLAD from a plain loop. The sums are exact, so
// the bits equal the portable loop's whatever the order.
#include <cstdint>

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

// Short rows (Stride 4 or 8): the inputs stay in registers for every row.
// Stride 4: one LDM fetches two rows; Stride 8: one LDM fetches one row.
template <int Stride>
inline void mac_two_short_rows(const std::int16_t* w, const std::uint32_t (&xw)[Stride / 2], std::int32_t& acc_a,
                               std::int32_t& acc_b) {
  static_assert(Stride == 4 || Stride == 8, "short rows only");
  std::int32_t a = acc_a, b = acc_b;
  if constexpr (Stride == 4) {
    asm("ldmia %[w], {r9, r10, r11, r12}\n\t"
        "smlad %[a], r9, %[x0], %[a]\n\t"
        "smlad %[a], r10, %[x1], %[a]\n\t"
        "smlad %[b], r11, %[x0], %[b]\n\t"
        "smlad %[b], r12, %[x1], %[b]"
        : [a] "+r"(a), [b] "+r"(b)
        : [w] "r"(w), [x0] "r"(xw[0]), [x1] "r"(xw[1])
        : "r9", "r10", "r11", "r12", "memory");
  } else {
    asm("ldmia %[w], {r9, r10, r11, r12}\n\t"
        "smlad %[a], r9, %[x0], %[a]\n\t"
        "smlad %[a], r10, %[x1], %[a]\n\t"
        "smlad %[a], r11, %[x2], %[a]\n\t"
        "smlad %[a], r12, %[x3], %[a]\n\t"
        "ldrd r9, r10, [%[w], #16]\n\t"
        "ldrd r11, r12, [%[w], #24]\n\t"
        "smlad %[b], r9, %[x0], %[b]\n\t"
        "smlad %[b], r10, %[x1], %[b]\n\t"
        "smlad %[b], r11, %[x2], %[b]\n\t"
        "smlad %[b], r12, %[x3], %[b]"
        : [a] "+r"(a), [b] "+r"(b)
        : [w] "r"(w), [x0] "r"(xw[0]), [x1] "r"(xw[1]), [x2] "r"(xw[2]), [x3] "r"(xw[3])
        : "r9", "r10", "r11", "r12", "memory");
  }
  acc_a = a;
  acc_b = b;
}

}  // namespace imbrt::dsp
