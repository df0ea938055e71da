#pragma once
// Fully connected layers whose weights are read in place from a validated v2
// blob (docs/blob-format.md): DenseViewT<Scalar, In, Out, Act> has the
// interface of DenseT (kIn, kOut, kActivation, InVec, OutVec, forward) but
// holds only pointers into the blob, bound by core/blob/load_network.hpp
// after validation, so a model costs a few bytes of RAM and the weights stay
// in flash. Contract: the blob's bytes must outlive every layer bound to them
// and must not change while bound.
//  - float: row-major [Out][In] f32 weights and f32 biases, word-aligned; on a
//    Cortex-M FPU the VFP kernel (dense_f32_vfp.hpp), elsewhere Eigen over a
//    row-major Map (the host's owning DenseT keeps column-major copies where
//    that is faster: bench/results/inference.md).
//  - Fixed16: the same integer kernel as DenseT<Fixed16> (dense_fixed16.hpp)
//    over [Out][stride] int16 rows with zero padding, so the bits are equal.
// Loading reads little-endian values through typed pointers: little-endian
// targets only (static_assert below).
#include <bit>

#include "core/nn/dense.hpp"

namespace imbrt {

static_assert(std::endian::native == std::endian::little, "in-place weights are little-endian blob bytes");

template <class Scalar, int In, int Out, Activation Act>
struct DenseViewT;

template <int In, int Out, Activation Act>
struct DenseViewT<float, In, Out, Act> {
  static_assert(In >= 1 && In <= 256 && Out >= 1 && Out <= 256, "blob format limits dims to 1..256");
  using Scalar = float;
  static constexpr int kIn = In;
  static constexpr int kOut = Out;
  static constexpr Activation kActivation = Act;
  static constexpr bool kInPlace = true;
  static constexpr int kStride = In;  // float rows are not padded
  using Owning = DenseF32<In, Out, Act>;
  using InVec = typename Owning::InVec;
  using OutVec = typename Owning::OutVec;

  const float* weight = nullptr;  // [Out][In], row-major
  const float* bias = nullptr;    // [Out]

  float weight_at(int o, int i) const { return weight[o * In + i]; }
  void bind(const float* w, const float* b) {
    weight = w;
    bias = b;
  }

  void forward(const InVec& x, OutVec& y) const {
#if defined(IMBRT_DENSE_F32_VFP)
    vfp::dense_rows<In, Out, Act == Activation::relu>(weight, bias, x.data(), y.data());
    if constexpr (Act == Activation::tanh) Owning::activate(y);
#else
    // Eigen wants a vector's natural order: a 1-row matrix is a row vector.
    constexpr int kOrder = Out == 1 && In != 1 ? Eigen::RowMajor : In == 1 ? Eigen::ColMajor : Eigen::RowMajor;
    const Eigen::Map<const Eigen::Matrix<float, Out, In, kOrder>> w(weight);
    y.noalias() = w * x;
    y += Eigen::Map<const OutVec>(bias);
    Owning::activate(y);
#endif
  }
};

template <int In, int Out, Activation Act>
struct DenseViewT<Fixed16, In, Out, Act> : DenseFixed16<In, Out, Act, BlobFixed16Weights<In, Out>> {};

}  // namespace imbrt
