#pragma once
// An in-repository stand-in for RTNeural's compile-time model (RTNeural::ModelT
// with DenseT / ReLuActivationT / TanhActivationT, Eigen backend), so the
// comparison in bench_vs_rtneural runs without fetched code. It copies the
// structure of RTNeural's Eigen layers: a fixed-size Out x (In + 1) weight
// matrix whose last column is the bias, the input copied into an In + 1 vector
// ending in 1, one matrix-vector product, then the activation as an Eigen
// array expression on the layer's own output buffer.
#include "core/nn/eigen.hpp"

#include <array>
#include <tuple>

namespace imbrt::bench {

enum class StandinAct { relu, tanh, identity };

template <int In, int Out, StandinAct Act>
struct StandinDense {
  static constexpr int kIn = In;
  static constexpr int kOut = Out;
  Eigen::Matrix<float, Out, In + 1> weights = Eigen::Matrix<float, Out, In + 1>::Zero();  // last column: bias
  Eigen::Matrix<float, In + 1, 1> ins = Eigen::Matrix<float, In + 1, 1>::Unit(In);         // last entry stays 1
  Eigen::Matrix<float, Out, 1> outs = Eigen::Matrix<float, Out, 1>::Zero();

  void forward(const Eigen::Matrix<float, In, 1>& x) {
    for (int i = 0; i < In; ++i) ins(i) = x(i);
    outs.noalias() = weights * ins;
    if constexpr (Act == StandinAct::relu) outs = outs.array().max(0.0f);
    if constexpr (Act == StandinAct::tanh) outs = outs.array().tanh();
  }
};

template <class... Layers>
struct StandinModel {
  std::tuple<Layers...> layers;
  using First = std::tuple_element_t<0, std::tuple<Layers...>>;
  using Last = std::tuple_element_t<sizeof...(Layers) - 1, std::tuple<Layers...>>;

  const Eigen::Matrix<float, Last::kOut, 1>& forward(const std::array<float, First::kIn>& in) {
    Eigen::Matrix<float, First::kIn, 1> x;
    for (int i = 0; i < First::kIn; ++i) x(i) = in[i];
    run<0>(x);
    return std::get<sizeof...(Layers) - 1>(layers).outs;
  }

 private:
  template <std::size_t I, class V>
  void run(const V& x) {
    std::get<I>(layers).forward(x);
    if constexpr (I + 1 < sizeof...(Layers)) run<I + 1>(std::get<I>(layers).outs);
  }
};

}  // namespace imbrt::bench
