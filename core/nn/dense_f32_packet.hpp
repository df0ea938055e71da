#pragma once
// The float dense kernel on SIMD hosts (x86 SSE/AVX/AVX-512), column-major
// weights: y = W·x + b with, for every output, exactly the operations and
// order of Eigen's own product (so results stay bit-identical with the Eigen
// expression it replaces, tests/core/nn/test_dense_packet.cpp):
//   - In >= 8: Eigen's matrix-vector kernel: acc = +0, then
//     acc = pmadd(W(:,j), x[j], acc) for j = 0, 1, ..., In-1 (from 128
//     inputs on, in blocks of 16 columns summed into the result);
//   - In < 8: Eigen's coefficient-based (lazy) product: acc = W(:,0)·x[0],
//     then the same pmadd chain from j = 1.
// It is written with Eigen's packet primitives, so each lane's operation is
// the one Eigen uses on the same ISA (fused on FMA machines, not on v2).
//
// Why it is faster: every output's sum is one chain of dependent
// multiply-adds as long as the layer's input, and that chain (not the FMA
// throughput) bounds a batch-1 forward pass. In the matrix-vector form the
// terms with x[j] == 0 (after a ReLU, typically half of them) are skipped: acc
// starts at +0 and is never -0, so adding W(:,j)·(±0) = ±0 leaves it unchanged
// bit for bit, as long as W is finite (the blob loader refuses non-finite
// weights, core/blob/load_network.hpp). The accumulators stay in registers for
// a tile of up to kTilePackets packets of outputs.
//
// Skipping makes the time data-dependent (never dearer than running every
// term, bench/results/vs-rtneural.md); a build that wants the same work for
// every input defines IMBRT_DENSE_SKIP_ZERO_INPUTS=0. The microcontroller
// kernels (dense_f32_vfp.hpp, dense_fixed16*.hpp) do not skip.
#include "core/nn/eigen.hpp"

#include <bit>
#include <cstdint>
#include <utility>
#if defined(__AVX__)
#include <immintrin.h>
#endif

#if defined(EIGEN_VECTORIZE) && !defined(EIGEN_DONT_VECTORIZE)
#define IMBRT_DENSE_F32_PACKET 1
#ifndef IMBRT_DENSE_SKIP_ZERO_INPUTS
#define IMBRT_DENSE_SKIP_ZERO_INPUTS 1
#endif

namespace imbrt::packet {

template <int Out>
using PacketFor = typename Eigen::internal::find_best_packet<float, Out>::type;

// The shapes this kernel reproduces exactly: Eigen's packet paths with no
// scalar tail (Out a multiple of the packet), not the outer product (In == 1)
// nor the inner product (Out == 1), which Eigen orders differently.
template <int In, int Out>
inline constexpr bool kSupported = In > 1 && Out > 1 && Out % Eigen::internal::unpacket_traits<PacketFor<Out>>::size == 0;

// Bit j of word k: x[64k + j] != 0 (NaN counts as non-zero, so it propagates).
template <int In>
struct NonZeroMask {
  static constexpr int kWords = (In + 63) / 64;
  std::uint64_t word[kWords];
  NonZeroMask() = default;
  // Every input counted as non-zero: the worst case of the skipping kernel.
  static NonZeroMask all() {
    NonZeroMask nz;
    for (int k = 0; k < kWords; ++k) nz.word[k] = In - 64 * k >= 64 ? ~std::uint64_t{0} : (std::uint64_t{1} << (In - 64 * k)) - 1;
    return nz;
  }
  explicit NonZeroMask(const float* x) {
    for (int k = 0; k < kWords; ++k) {
      std::uint64_t m = 0;
      int j = 0;
#if defined(__AVX__)
      // Eight at a time (a scalar loop costs about a cycle per input).
      for (; j + 8 <= 64 && 64 * k + j + 8 <= In; j += 8) {
        const __m256 v = _mm256_loadu_ps(x + 64 * k + j);
        const auto bits = static_cast<unsigned>(_mm256_movemask_ps(_mm256_cmp_ps(v, _mm256_setzero_ps(), _CMP_NEQ_UQ)));
        m |= std::uint64_t{bits} << j;
      }
#endif
      for (; j < 64 && 64 * k + j < In; ++j) m |= std::uint64_t{!(x[64 * k + j] == 0.0f)} << j;
      word[k] = m;
    }
  }
};

// Calls f(p) for p = 0 .. N-1 as straight-line code (the accumulators must
// stay in registers: a loop over an array of packets spills them).
template <int N, class F>
EIGEN_ALWAYS_INLINE void unrolled(F&& f) {
  [&]<int... P>(std::integer_sequence<int, P...>) { (f(P), ...); }(std::make_integer_sequence<int, N>{});
}

// Outputs [Row0, Row0 + Packets·size) of y.
template <int In, int Out, int Row0, int Packets>
EIGEN_ALWAYS_INLINE void dense_tile(const float* w, const float* b, const float* x, const NonZeroMask<In>& nz, float* y) {
  using namespace Eigen::internal;
  using P = PacketFor<Out>;
  constexpr int kSize = unpacket_traits<P>::size;
  P acc[Packets];
  const auto column = [&](int j) {
    const P xj = pset1<P>(x[j]);
    const float* col = w + j * Out + Row0;
    unrolled<Packets>([&](int p) { acc[p] = pmadd(ploadu<P>(col + p * kSize), xj, acc[p]); });
  };
  if constexpr (In >= 8 && In < 128) {
    unrolled<Packets>([&](int p) { acc[p] = pset1<P>(0.0f); });
    for (int k = 0; k < NonZeroMask<In>::kWords; ++k)
      for (std::uint64_t m = nz.word[k]; m != 0; m &= m - 1) column(64 * k + std::countr_zero(m));
  } else if constexpr (In >= 128) {
    // Eigen sums blocks of 16 columns, each from +0, into the result
    // (res = pmadd(block, 1, res)); a block of zeros adds +0: skipped.
    P res[Packets];
    unrolled<Packets>([&](int p) { res[p] = pset1<P>(0.0f); });
    const P one = pset1<P>(1.0f);
    for (int j0 = 0; j0 < In; j0 += 16) {
      std::uint64_t m = (nz.word[j0 / 64] >> (j0 % 64)) & 0xFFFFu;
      if (m == 0) continue;
      unrolled<Packets>([&](int p) { acc[p] = pset1<P>(0.0f); });
      for (; m != 0; m &= m - 1) column(j0 + std::countr_zero(m));
      unrolled<Packets>([&](int p) { res[p] = pmadd(acc[p], one, res[p]); });
    }
    unrolled<Packets>([&](int p) { acc[p] = res[p]; });
  } else {
    const P x0 = pset1<P>(x[0]);
    unrolled<Packets>([&](int p) { acc[p] = pmul(ploadu<P>(w + Row0 + p * kSize), x0); });
    for (int j = 1; j < In; ++j) column(j);
  }
  unrolled<Packets>([&](int p) { pstoreu(y + Row0 + p * kSize, padd(acc[p], ploadu<P>(b + Row0 + p * kSize))); });
}

// Enough accumulators to cover the FMA latency, few enough to stay in registers.
inline constexpr int kTilePackets = 8;

template <int In, int Out, int Row0>
EIGEN_ALWAYS_INLINE void dense_tiles(const float* w, const float* b, const float* x, const NonZeroMask<In>& nz, float* y) {
  constexpr int kSize = Eigen::internal::unpacket_traits<PacketFor<Out>>::size;
  constexpr int kLeft = (Out - Row0) / kSize;
  constexpr int kPackets = kLeft < kTilePackets ? kLeft : kTilePackets;
  if constexpr (kPackets > 0) {
    dense_tile<In, Out, Row0, kPackets>(w, b, x, nz, y);
    dense_tiles<In, Out, Row0 + kPackets * kSize>(w, b, x, nz, y);
  }
}

// w: column-major Out x In; b, y: Out; x: In. SkipZeroInputs = false runs
// every term (the benchmark's worst case; the same result).
template <int In, int Out, bool SkipZeroInputs = IMBRT_DENSE_SKIP_ZERO_INPUTS != 0>
inline void dense_colmajor(const float* w, const float* b, const float* x, float* y) {
  static_assert(kSupported<In, Out>);
  dense_tiles<In, Out, 0>(w, b, x, SkipZeroInputs ? NonZeroMask<In>(x) : NonZeroMask<In>::all(), y);
}

}  // namespace imbrt::packet

#endif
