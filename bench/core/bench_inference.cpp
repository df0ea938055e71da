// ns per forward pass of the cart-pole actor (4 -> 64 -> 64 -> 1, tanh) and
// VE (5 -> 64 -> 64 -> 4, residual), float and Fixed16, single thread.
// Results and the command line: bench/results/inference.md.
#include <benchmark/benchmark.h>

#include <array>
#include <cstdint>
#include <random>
#include <cstring>
#include <tuple>
#include <vector>

#include "bench/core/random_model.hpp"
#include "core/plants/cartpole/profile.hpp"

namespace {

using namespace imbrt;
using bench::randomise;

// In place (DenseViewT): the same weights laid out as a v2 blob stores them
// (row-major, int16 rows padded to the kernel's stride, 8-byte aligned
// arrays), bound by pointer; the storage lives as long as the process.
template <class ViewLayer, class Layer>
void bind_layer(ViewLayer& v, const Layer& l) {
  static std::vector<std::vector<std::uint64_t>> keep;  // 8-byte aligned arrays
  auto array = [](std::size_t bytes) { return keep.emplace_back((bytes + 7) / 8).data(); };
  if constexpr (std::is_same_v<typename Layer::Scalar, float>) {
    auto* w = reinterpret_cast<float*>(array(4u * Layer::kIn * Layer::kOut));
    auto* b = reinterpret_cast<float*>(array(4u * Layer::kOut));
    for (int o = 0; o < Layer::kOut; ++o) {
      for (int i = 0; i < Layer::kIn; ++i) w[o * Layer::kIn + i] = l.weight(o, i);
      b[o] = l.bias[o];
    }
    v.bind(w, b);
  } else {
    auto* w = reinterpret_cast<std::int16_t*>(array(sizeof l.weight));
    auto* b = reinterpret_cast<std::int32_t*>(array(sizeof l.bias));
    std::memcpy(w, l.weight.data(), sizeof l.weight);
    std::memcpy(b, l.bias.data(), sizeof l.bias);
    v.bind(w, b);
    v.acc_shift = l.acc_shift;
    v.act_shift = l.act_shift;
  }
}

template <class ViewModel, class Model>
void bind_to_copy_of(ViewModel& v, const Model& m) {
  [&]<std::size_t... I>(std::index_sequence<I...>) {
    (bind_layer(std::get<I>(v.layers), std::get<I>(m.layers)), ...);
  }(std::make_index_sequence<Model::kLayers>{});
  v.norm = m.norm;
}

template <class Model>
constexpr long macs() {
  return [&]<std::size_t... I>(std::index_sequence<I...>) {
    return ((long{Model::template Layer<I>::kIn} * Model::template Layer<I>::kOut) + ...);
  }(std::make_index_sequence<Model::kLayers>{});
}

// Two FLOPs (multiply + add) per MAC; reported as FLOP/s by the counter.
template <class Model>
void add_flops_counter(benchmark::State& state) {
  state.counters["FLOP/s"] = benchmark::Counter(2.0 * macs<Model>(), benchmark::Counter::kIsIterationInvariantRate);
}

// Model, or (with Owning) an in-place model bound to Owning's weights.
template <class Model, class Owning = void>
void prepare(Model& model) {
  if constexpr (std::is_void_v<Owning>) {
    randomise(model, 7);
  } else {
    static Owning owning;
    randomise(owning, 7);
    bind_to_copy_of(model, owning);
  }
}

template <class Model, class Owning = void>
void BM_Forward(benchmark::State& state) {
  static Model model;
  prepare<Model, Owning>(model);
  std::array<float, Model::kIn> in{};
  for (int i = 0; i < Model::kIn; ++i) in[i] = 0.1f * (i + 1);
  std::array<float, Model::kOut> out{};
  for (auto _ : state) {
    model.forward(in, out);
    benchmark::DoNotOptimize(out);
    in[0] = 0.001f - in[0];  // defeat hoisting without costing anything measurable
  }
  add_flops_counter<Model>(state);
}

template <class Model, class Owning = void>
void BM_ForwardQ16(benchmark::State& state) {
  static Model model;
  prepare<Model, Owning>(model);
  std::array<std::int32_t, Model::kIn> in{};
  for (int i = 0; i < Model::kIn; ++i) in[i] = 6554 * (i + 1);
  std::array<std::int32_t, Model::kOut> out{};
  for (auto _ : state) {
    model.forward_q16(in, out);
    benchmark::DoNotOptimize(out);
    in[0] ^= 1;
  }
  add_flops_counter<Model>(state);
}

template <int Storage>
using ActorF32 = MlpT<float, DenseF32<4, 64, Activation::relu, Storage>, DenseF32<64, 64, Activation::relu, Storage>,
                      DenseF32<64, 1, Activation::tanh, Storage>>;
template <int Storage>
using VeF32 = ResidualMlpT<float, DenseF32<5, 64, Activation::relu, Storage>, DenseF32<64, 64, Activation::relu, Storage>,
                           DenseF32<64, 4, Activation::identity, Storage>>;

BENCHMARK(BM_Forward<CartpoleActor<float>>)->Name("actor/float");
BENCHMARK(BM_Forward<CartpoleVe<float>>)->Name("ve/float");
BENCHMARK(BM_Forward<CartpoleActor<Fixed16>>)->Name("actor/fixed16_float_io");
BENCHMARK(BM_Forward<CartpoleVe<Fixed16>>)->Name("ve/fixed16_float_io");
BENCHMARK(BM_ForwardQ16<CartpoleActor<Fixed16>>)->Name("actor/fixed16_q16_io");
BENCHMARK(BM_ForwardQ16<CartpoleVe<Fixed16>>)->Name("ve/fixed16_q16_io");
// The default float storage order is kDefaultDenseStorage; both orders are
// measured explicitly so the choice can be checked on any machine.
BENCHMARK(BM_Forward<ActorF32<Eigen::RowMajor>>)->Name("actor/float_rowmajor");
BENCHMARK(BM_Forward<VeF32<Eigen::RowMajor>>)->Name("ve/float_rowmajor");
BENCHMARK(BM_Forward<ActorF32<Eigen::ColMajor>>)->Name("actor/float_colmajor");
BENCHMARK(BM_Forward<VeF32<Eigen::ColMajor>>)->Name("ve/float_colmajor");
// Weights read in place (the firmware's models), against the copies above.
BENCHMARK(BM_Forward<CartpoleActor<float, DenseViewT>, CartpoleActor<float>>)->Name("actor/float_in_place");
BENCHMARK(BM_Forward<CartpoleVe<float, DenseViewT>, CartpoleVe<float>>)->Name("ve/float_in_place");
BENCHMARK(BM_ForwardQ16<CartpoleActor<Fixed16, DenseViewT>, CartpoleActor<Fixed16>>)->Name("actor/fixed16_q16_io_in_place");
BENCHMARK(BM_ForwardQ16<CartpoleVe<Fixed16, DenseViewT>, CartpoleVe<Fixed16>>)->Name("ve/fixed16_q16_io_in_place");

}  // namespace
