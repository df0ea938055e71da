#pragma once
// A fully connected layer y = act(W·x + b) with compile-time shapes, templated
// on the number type. This file holds the primary template and the float
// kernel (Eigen fixed-size, weights inside the object, no heap); the Fixed16
// integer kernel is in dense_fixed16.hpp.
#include "core/nn/eigen.hpp"

#include "core/nn/activation.hpp"
#include "core/nn/dense_f32_packet.hpp"
#if defined(__arm__) && defined(__ARM_FP) && (__ARM_FP & 4) && defined(__ARM_ARCH_ISA_THUMB) && __ARM_ARCH_PROFILE == 'M'
#include "core/nn/dense_f32_vfp.hpp"
#define IMBRT_DENSE_F32_VFP 1
#endif

namespace imbrt {

template <class Scalar, int In, int Out, Activation Act>
struct DenseT;

// Storage order of float weights, chosen by measurement: row-major was faster
// on Cortex-M4 (shared/notes/embedded-toolchain.md), column-major is about 2x
// faster on x86 with AVX-512 for these shapes (bench/results/inference.md).
// The template parameter lets the benchmark compare both.
#if defined(__arm__) || defined(__aarch64__)
inline constexpr int kDefaultDenseStorage = Eigen::RowMajor;
#else
inline constexpr int kDefaultDenseStorage = Eigen::ColMajor;
#endif

template <int In, int Out, Activation Act, int Storage = kDefaultDenseStorage>
struct DenseF32 {
  static_assert(In >= 1 && In <= 256 && Out >= 1 && Out <= 256, "blob format limits dims to 1..256");
  using Scalar = float;
  static constexpr int kIn = In;
  static constexpr int kOut = Out;
  static constexpr Activation kActivation = Act;
  static constexpr bool kInPlace = false;  // weights copied in (dense_view.hpp: read from the blob)
  // Eigen requires vectors to have their natural storage order.
  static constexpr int kStorage = (In == 1 && Out != 1)   ? Eigen::ColMajor
                                  : (Out == 1 && In != 1) ? Eigen::RowMajor
                                                          : Storage;
  using InVec = Eigen::Matrix<float, In, 1>;
  using OutVec = Eigen::Matrix<float, Out, 1>;
  using WeightMatrix = Eigen::Matrix<float, Out, In, kStorage>;

  WeightMatrix weight = WeightMatrix::Zero();  // weight(o, i)
  OutVec bias = OutVec::Zero();

  void forward(const InVec& x, OutVec& y) const {
#if defined(IMBRT_DENSE_F32_VFP)
    if constexpr (kStorage == Eigen::RowMajor || In == 1) {
      forward_vfp(x, y);
      return;
    }
#endif
#if defined(IMBRT_DENSE_F32_PACKET)
    // The same bits as the Eigen expression below, sooner (dense_f32_packet.hpp).
    if constexpr (kStorage == Eigen::ColMajor && packet::kSupported<In, Out>) {
      packet::dense_colmajor<In, Out>(weight.data(), bias.data(), x.data(), y.data());
      activate(y);
      return;
    }
#endif
    y.noalias() = weight * x;
    y += bias;
    activate(y);
  }

  static void activate(OutVec& y) {
    if constexpr (Act == Activation::relu) {
      // A plain loop (vectorised by the compiler): Eigen's cwiseMax trips a
      // GCC 12 -Wmaybe-uninitialized false positive in the AVX-512 intrinsics.
      for (int o = 0; o < Out; ++o) y[o] = y[o] > 0.0f ? y[o] : 0.0f;
    } else if constexpr (Act == Activation::tanh) {
      y = y.array().tanh().matrix();
    }
  }

 private:
#if defined(IMBRT_DENSE_F32_VFP)
  // Cortex-M with a single-precision FPU: row-major weights, two rows at a
  // time (dense_f32_vfp.hpp).
  void forward_vfp(const InVec& x, OutVec& y) const {
    vfp::dense_rows<In, Out, Act == Activation::relu>(weight.data(), bias.data(), x.data(), y.data());
    if constexpr (Act == Activation::tanh) activate(y);
  }
#endif
};

template <int In, int Out, Activation Act>
struct DenseT<float, In, Out, Act> : DenseF32<In, Out, Act> {};

}  // namespace imbrt

#include "core/nn/dense_fixed16.hpp"
