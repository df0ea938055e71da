#pragma once
// A multilayer perceptron composed at compile time from layers (DenseT...),
// with its normalisation and output scaling inside, so callers work in
// physical units. Weights live inside the object: no heap, sizes fixed.
//
//   MlpT<float, DenseT<float, 4, 64, Activation::relu>, ...>         plain
//   ResidualMlpT<float, ...>   physical_out = physical_in[0:kOut] + scaled f(x)
//
// Blobs are loaded into these by core/blob/load_network.hpp; forward() runs
// without checks (all validation happened at load time).
#include <array>
#include <cstddef>
#include <cstdint>
#include <tuple>
#include <type_traits>

#include "core/nn/fixed16.hpp"
#include "core/nn/normalisation.hpp"

namespace imbrt {

namespace detail {
template <class... Layers>
constexpr bool layer_chain_ok() {
  constexpr std::array<int, sizeof...(Layers)> ins{Layers::kIn...};
  constexpr std::array<int, sizeof...(Layers)> outs{Layers::kOut...};
  for (std::size_t i = 1; i < ins.size(); ++i)
    if (ins[i] != outs[i - 1]) return false;
  return true;
}
}  // namespace detail

template <class Scalar, bool Residual, class... Layers>
class BasicMlpT {
 public:
  static constexpr int kLayers = static_cast<int>(sizeof...(Layers));
  static_assert(kLayers >= 1 && kLayers <= 8, "blob format allows 1..8 layers");
  static_assert((std::is_same_v<typename Layers::Scalar, Scalar> && ...), "all layers must use the model's Scalar");

  template <std::size_t I>
  using Layer = std::tuple_element_t<I, std::tuple<Layers...>>;
  using First = Layer<0>;
  using Last = Layer<kLayers - 1>;
  using ScalarType = Scalar;
  static constexpr int kIn = First::kIn;
  static constexpr int kOut = Last::kOut;
  static constexpr bool kResidual = Residual;
  static_assert(!Residual || kOut <= kIn, "residual needs output_dim <= input_dim");
  static_assert(detail::layer_chain_ok<Layers...>(), "each layer's input count must equal the previous layer's output count");

  std::tuple<Layers...> layers;
  NormalisationT<Scalar, kIn, kOut> norm;

  // Physical units in, physical units out. For Fixed16 models this converts
  // to Q16.16 at the boundary and runs the integer-only path.
  void forward(const std::array<float, kIn>& physical_in, std::array<float, kOut>& physical_out) const {
    if constexpr (std::is_same_v<Scalar, float>) {
      typename First::InVec x;
      for (int i = 0; i < kIn; ++i) x[i] = (physical_in[i] - norm.input_offset[i]) * norm.input_scale[i];
      typename Last::OutVec y;
      run_layers<0>(x, y);
      for (int j = 0; j < kOut; ++j) {
        float p = y[j] * norm.output_scale[j] + norm.output_offset[j];
        if constexpr (Residual) p += physical_in[j];
        physical_out[j] = p;
      }
    } else {
      std::array<std::int32_t, kIn> in_q{};
      for (int i = 0; i < kIn; ++i) in_q[i] = fx::q16_from_float(physical_in[i]);
      std::array<std::int32_t, kOut> out_q{};
      forward_q16(in_q, out_q);
      for (int j = 0; j < kOut; ++j) physical_out[j] = fx::q16_to_float(out_q[j]);
    }
  }

  // Integer-only entry point of fixed-point models: physical values in
  // Q16.16 (value = int32 / 65536), saturating.
  void forward_q16(const std::array<std::int32_t, kIn>& physical_in, std::array<std::int32_t, kOut>& physical_out) const
    requires std::is_same_v<Scalar, Fixed16>
  {
    alignas(8) alignas(typename First::InVec) typename First::InVec x;
    for (int i = 0; i < kIn; ++i) {
      const std::int32_t centred = fx::sub_saturate32(physical_in[i], norm.input_offset_q16[i]);
      x[i] = fx::apply_saturate16(norm.input_multiplier[i], centred);
    }
    typename Last::OutVec y;
    run_layers<0>(x, y);
    for (int j = 0; j < kOut; ++j) {
      std::int64_t p = ((norm.output_multiplier[j].half_step(y[j]) + 1) >> 1) + norm.output_offset_q16[j];
      if constexpr (Residual) p += physical_in[j];
      physical_out[j] = fx::saturate32(p);
    }
  }

 private:
  template <std::size_t I>
  void run_layers(const typename Layer<I>::InVec& x, typename Last::OutVec& y) const {
    if constexpr (I + 1 == sizeof...(Layers)) {
      std::get<I>(layers).forward(x, y);
    } else {
      // Word-aligned, so the Cortex-M DSP kernel loads it in place (no copy).
      alignas(8) alignas(typename Layer<I>::OutVec) typename Layer<I>::OutVec h;
      std::get<I>(layers).forward(x, h);
      run_layers<I + 1>(h, y);
    }
  }
};

template <class Scalar, class... Layers>
using MlpT = BasicMlpT<Scalar, false, Layers...>;

template <class Scalar, class... Layers>
using ResidualMlpT = BasicMlpT<Scalar, true, Layers...>;

}  // namespace imbrt
