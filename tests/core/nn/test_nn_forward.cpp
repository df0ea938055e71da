// Float forward passes against an independent double-precision computation,
// for several compile-time shapes, loaded through a blob.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "core/blob/blob_reader.hpp"
#include "core/blob/load_network.hpp"
#include "core/plants/cartpole/profile.hpp"
#include "core/nn/dense.hpp"
#include "core/nn/mlp.hpp"
#include "tests/core/blob/test_blob_builder.hpp"

namespace imbrt {
namespace {

using test::LayerShape;
using test::TestBlob;
using test::TestNetwork;

template <class Model>
std::vector<LayerShape> shapes_of() {
  std::vector<LayerShape> s;
  [&]<std::size_t... I>(std::index_sequence<I...>) {
    (s.push_back({Model::template Layer<I>::kOut, Model::template Layer<I>::kActivation}), ...);
  }(std::make_index_sequence<Model::kLayers>{});
  return s;
}

// Loads a random network of Model's shape and compares 200 random inputs
// with the double reference. Returns the worst relative error seen.
template <class Model>
double worst_error_against_reference(std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  TestBlob blob;
  blob.networks.push_back(test::random_network(Role::actor, Model::kIn, shapes_of<Model>(), Model::kResidual, rng));
  const TestNetwork& net = blob.networks[0];
  const auto bytes = test::encode(blob);
  BlobView view;
  EXPECT_EQ(parse_blob(test::as_span(bytes), view), Status::ok);
  static Model model;  // static: large shapes would strain the test's stack
  EXPECT_EQ(load_network(view, Role::actor, model), Status::ok);
  double worst = 0;
  for (int n = 0; n < 200; ++n) {
    const auto p = test::random_physical_input(net, rng);
    std::array<float, Model::kIn> in{};
    std::copy(p.begin(), p.end(), in.begin());
    std::array<float, Model::kOut> out{};
    model.forward(in, out);
    const auto ref = test::reference_forward(net, p);
    for (int j = 0; j < Model::kOut; ++j)
      worst = std::max(worst, std::abs(out[j] - ref[j]) / (1.0 + std::abs(ref[j])));
  }
  return worst;
}

// float32 has 24 bits of mantissa; these networks sum at most 64 terms per
// layer, so errors stay far below 1e-5 relative. A wrong index, activation or
// normalisation shows up as errors of order 1.
constexpr double kTolerance = 1e-5;

TEST(FloatForward, SingleNeuron) {
  using M = MlpT<float, DenseT<float, 1, 1, Activation::identity>>;
  EXPECT_LT(worst_error_against_reference<M>(1), kTolerance);
}

TEST(FloatForward, TwoLayerTanh) {
  using M = MlpT<float, DenseT<float, 3, 7, Activation::tanh>, DenseT<float, 7, 2, Activation::identity>>;
  EXPECT_LT(worst_error_against_reference<M>(2), kTolerance);
}

TEST(FloatForward, WideToNarrowReluStack) {
  using M = MlpT<float, DenseT<float, 8, 16, Activation::relu>, DenseT<float, 16, 16, Activation::relu>,
                 DenseT<float, 16, 3, Activation::identity>>;
  EXPECT_LT(worst_error_against_reference<M>(3), kTolerance);
}

TEST(FloatForward, OneInputManyOutputs) {
  using M = MlpT<float, DenseT<float, 1, 9, Activation::relu>, DenseT<float, 9, 5, Activation::tanh>>;
  EXPECT_LT(worst_error_against_reference<M>(4), kTolerance);
}

TEST(FloatForward, ResidualNetwork) {
  using M = ResidualMlpT<float, DenseT<float, 6, 12, Activation::tanh>, DenseT<float, 12, 3, Activation::identity>>;
  EXPECT_LT(worst_error_against_reference<M>(5), kTolerance);
}

TEST(FloatForward, CartpoleShapes) {
  EXPECT_LT(worst_error_against_reference<CartpoleActor<float>>(6), kTolerance);
  EXPECT_LT(worst_error_against_reference<CartpoleVe<float>>(7), kTolerance);
  EXPECT_LT(worst_error_against_reference<CartpoleFallback<float>>(8), kTolerance);
}

TEST(FloatForward, EightLayers) {
  using L = DenseT<float, 5, 5, Activation::tanh>;
  using M = MlpT<float, DenseT<float, 2, 5, Activation::relu>, L, L, L, L, L, L, DenseT<float, 5, 1, Activation::identity>>;
  EXPECT_LT(worst_error_against_reference<M>(9), kTolerance);
}

TEST(FloatForward, ColumnMajorStorageComputesTheSame) {
  using Row = MlpT<float, DenseF32<4, 16, Activation::relu, Eigen::RowMajor>, DenseF32<16, 2, Activation::tanh, Eigen::RowMajor>>;
  using Col = MlpT<float, DenseF32<4, 16, Activation::relu, Eigen::ColMajor>, DenseF32<16, 2, Activation::tanh, Eigen::ColMajor>>;
  EXPECT_LT(worst_error_against_reference<Row>(10), kTolerance);
  EXPECT_LT(worst_error_against_reference<Col>(10), kTolerance);
}

TEST(FloatForward, DefaultModelIsZeroWeightsUnitNormalisation) {
  CartpoleVe<float> ve;  // never loaded: residual of a zero network is the input
  const std::array<float, 5> in{0.5f, -1.0f, 0.1f, 2.0f, 0.3f};
  std::array<float, 4> out{};
  ve.forward(in, out);
  for (int j = 0; j < 4; ++j) EXPECT_EQ(out[j], in[j]);
}

}  // namespace
}  // namespace imbrt
