#pragma once
// Random weights for the inference benchmarks (bench_inference,
// bench_vs_rtneural): the same seed gives the same model in both.
#include <cstdint>
#include <random>
#include <tuple>
#include <type_traits>

#include "core/nn/dense.hpp"
#include "core/nn/mlp.hpp"

namespace imbrt::bench {

// Random weights of a plausible magnitude; timing does not depend on values
// except through ReLU sparsity and tanh, which these keep realistic.
template <class Model>
void randomise(Model& m, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  std::apply(
      [&](auto&... layer) {
        auto fill = [&](auto& l) {
          using L = std::remove_reference_t<decltype(l)>;
          if constexpr (std::is_same_v<typename L::Scalar, float>) {
            for (int o = 0; o < L::kOut; ++o) {
              for (int i = 0; i < L::kIn; ++i) l.weight(o, i) = u(rng) * 0.3f;
              l.bias[o] = 0.1f * u(rng);
            }
          } else {
            for (int o = 0; o < L::kOut; ++o)  // within the headroom rule
              for (int i = 0; i < L::kIn; ++i) l.set_weight(o, i, static_cast<std::int16_t>(900 * u(rng)));
            for (auto& b : l.bias) b = static_cast<std::int32_t>(100000 * u(rng));
            l.set_formats(12, 12, L::kActivation == Activation::tanh ? 15 : 11);
          }
        };
        (fill(layer), ...);
      },
      m.layers);
  if constexpr (std::is_same_v<typename Model::ScalarType, Fixed16>) {
    for (auto& q : m.norm.input_multiplier) q = {1 << 30, 35};  // 2^-5: Q16.16 -> Q11, scale 1
    for (auto& q : m.norm.output_multiplier) q = {1 << 30, 25};  // 2^5: Q11 -> Q16.16
  }
}

}  // namespace imbrt::bench
