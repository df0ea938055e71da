#pragma once
// The float MAC kernel for Cortex-M cores with a single-precision FPU
// (Cortex-M4F/M7, VFPv4-D16): two rows at a time over row-major weights,
// each block of 8 inputs one VLDM of the inputs and one VLDM per row (8
// weights), then 16 VFMAs: 3 loads + 16 MACs, where GCC 12 issues a VLDR per
// operand. Each row's sum runs in input order with fused multiply-adds.
#include <cstdint>

namespace imbrt::vfp {

// acc_a += row a · x, acc_b += row b · x over N floats (a multiple of 4).
template <int N>
inline void mac_two_rows(const float* wa, const float* wb, const float* x, float& acc_a, float& acc_b) {
  static_assert(N % 4 == 0, "blocks of 8 and 4 inputs; the caller handles the rest");
  float a = acc_a, b = acc_b;
#pragma GCC unroll 32
  for (int i = 0; i + 8 <= N; i += 8) {
    asm("vldmia %[x]!, {s0-s7}\n\t"
        "vldmia %[wa]!, {s8-s15}\n\t"
        "vldmia %[wb]!, {s16-s23}\n\t"
        "vfma.f32 %[a], s8, s0\n\t"
        "vfma.f32 %[b], s16, s0\n\t"
        "vfma.f32 %[a], s9, s1\n\t"
        "vfma.f32 %[b], s17, s1\n\t"
        "vfma.f32 %[a], s10, s2\n\t"
        "vfma.f32 %[b], s18, s2\n\t"
        "vfma.f32 %[a], s11, s3\n\t"
        "vfma.f32 %[b], s19, s3\n\t"
        "vfma.f32 %[a], s12, s4\n\t"
        "vfma.f32 %[b], s20, s4\n\t"
        "vfma.f32 %[a], s13, s5\n\t"
        "vfma.f32 %[b], s21, s5\n\t"
        "vfma.f32 %[a], s14, s6\n\t"
        "vfma.f32 %[b], s22, s6\n\t"
        "vfma.f32 %[a], s15, s7\n\t"
        "vfma.f32 %[b], s23, s7"
        : [a] "+t"(a), [b] "+t"(b), [x] "+r"(x), [wa] "+r"(wa), [wb] "+r"(wb)
        :
        : "s0", "s1", "s2", "s3", "s4", "s5", "s6", "s7", "s8", "s9", "s10", "s11", "s12", "s13", "s14", "s15",
          "s16", "s17", "s18", "s19", "s20", "s21", "s22", "s23", "memory");
  }
  if constexpr (N % 8 == 4) {
    asm("vldmia %[x], {s0-s3}\n\t"
        "vldmia %[wa], {s8-s11}\n\t"
        "vldmia %[wb], {s16-s19}\n\t"
        "vfma.f32 %[a], s8, s0\n\t"
        "vfma.f32 %[b], s16, s0\n\t"
        "vfma.f32 %[a], s9, s1\n\t"
        "vfma.f32 %[b], s17, s1\n\t"
        "vfma.f32 %[a], s10, s2\n\t"
        "vfma.f32 %[b], s18, s2\n\t"
        "vfma.f32 %[a], s11, s3\n\t"
        "vfma.f32 %[b], s19, s3"
        : [a] "+t"(a), [b] "+t"(b)
        : [x] "r"(x), [wa] "r"(wa), [wb] "r"(wb)
        : "s0", "s1", "s2", "s3", "s8", "s9", "s10", "s11", "s16", "s17", "s18", "s19", "memory");
  }
  acc_a = a;
  acc_b = b;
}

// acc += row · x over N floats (a multiple of 4).
template <int N>
inline float mac_row(const float* w, const float* x, float acc) {
  static_assert(N % 4 == 0, "blocks of 8 and 4 inputs; the caller handles the rest");
#pragma GCC unroll 32
  for (int i = 0; i + 8 <= N; i += 8) {
    asm("vldmia %[x]!, {s0-s7}\n\t"
        "vldmia %[w]!, {s8-s15}\n\t"
        "vfma.f32 %[a], s8, s0\n\t"
        "vfma.f32 %[a], s9, s1\n\t"
        "vfma.f32 %[a], s10, s2\n\t"
        "vfma.f32 %[a], s11, s3\n\t"
        "vfma.f32 %[a], s12, s4\n\t"
        "vfma.f32 %[a], s13, s5\n\t"
        "vfma.f32 %[a], s14, s6\n\t"
        "vfma.f32 %[a], s15, s7"
        : [a] "+t"(acc), [x] "+r"(x), [w] "+r"(w)
        :
        : "s0", "s1", "s2", "s3", "s4", "s5", "s6", "s7", "s8", "s9", "s10", "s11", "s12", "s13", "s14", "s15", "memory");
  }
  if constexpr (N % 8 == 4) {
    asm("vldmia %[x], {s0-s3}\n\t"
        "vldmia %[w], {s8-s11}\n\t"
        "vfma.f32 %[a], s8, s0\n\t"
        "vfma.f32 %[a], s9, s1\n\t"
        "vfma.f32 %[a], s10, s2\n\t"
        "vfma.f32 %[a], s11, s3"
        : [a] "+t"(acc)
        : [x] "r"(x), [w] "r"(w)
        : "s0", "s1", "s2", "s3", "s8", "s9", "s10", "s11", "memory");
  }
  return acc;
}

// A whole layer over row-major weights w [Out][In] (In floats a row, word
// aligned): y = b + W·x, two rows at a time, inputs past the last multiple of
// 4 by scalar FMAs, ReLU while each sum is in a register (Relu); other
// activations are the caller's. Used by the owning and the in-place layer.
template <int In, int Out, bool Relu>
inline void dense_rows(const float* w, const float* bias, const float* x, float* y) {
  constexpr int kBlocked = In / 4 * 4;
  auto finish = [&](int o, float acc) {
    for (int i = kBlocked; i < In; ++i) acc = __builtin_fmaf(w[o * In + i], x[i], acc);
    if constexpr (Relu) acc = acc > 0.0f ? acc : 0.0f;
    return acc;
  };
  int o = 0;
  for (; o + 2 <= Out; o += 2) {
    float a = bias[o], b = bias[o + 1];
    if constexpr (kBlocked > 0) mac_two_rows<kBlocked>(w + o * In, w + (o + 1) * In, x, a, b);
    y[o] = finish(o, a);
    y[o + 1] = finish(o + 1, b);
  }
  if constexpr (Out % 2 == 1) {
    float a = bias[o];
    if constexpr (kBlocked > 0) a = mac_row<kBlocked>(w + o * In, x, a);
    y[o] = finish(o, a);
  }
}

}  // namespace imbrt::vfp
