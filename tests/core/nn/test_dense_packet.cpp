// The float dense layer (core/nn/dense_f32_packet.hpp on SIMD hosts) gives
// bit for bit the result of the Eigen expression it replaced,
//   y = weight * x; y += bias; activate(y),
// for the shipped shapes and others that exercise every path (lazy product
// In < 8, matrix-vector In >= 8, several register tiles, half packets), on
// inputs with exact zeros (skipped terms), -0, all-zero inputs and -0 biases.
#include <gtest/gtest.h>

#include <bit>
#include <cstdint>
#include <random>

#include "core/nn/dense.hpp"

namespace imbrt {
namespace {

template <class Layer>
typename Layer::OutVec eigen_reference(const Layer& l, const typename Layer::InVec& x) {
  typename Layer::OutVec y;
  y.noalias() = l.weight * x;
  y += l.bias;
  Layer::activate(y);
  return y;
}

// Fraction of exact zeros in the input, as after a ReLU.
template <class Layer>
void expect_bit_identical(std::uint64_t seed, double zero_fraction) {
  static Layer layer;  // large shapes: not on the stack
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  std::bernoulli_distribution zero(zero_fraction);
  for (int o = 0; o < Layer::kOut; ++o) {
    for (int i = 0; i < Layer::kIn; ++i) layer.weight(o, i) = u(rng);
    layer.bias[o] = (o % 7 == 3) ? -0.0f : 0.1f * u(rng);
  }
  for (int trial = 0; trial < 300; ++trial) {
    typename Layer::InVec x;
    for (int i = 0; i < Layer::kIn; ++i) {
      const bool z = trial == 0 || zero(rng);
      x[i] = z ? ((i % 2) ? -0.0f : 0.0f) : u(rng) * (trial % 3 == 0 ? 1e-20f : 1.0f);
    }
    typename Layer::OutVec y;
    layer.forward(x, y);
    const auto expected = eigen_reference(layer, x);
    for (int o = 0; o < Layer::kOut; ++o)
      ASSERT_EQ(std::bit_cast<std::uint32_t>(y[o]), std::bit_cast<std::uint32_t>(expected[o]))
          << Layer::kIn << "->" << Layer::kOut << " trial " << trial << " output " << o << ": " << y[o] << " vs "
          << expected[o];
  }
}

template <class Layer>
void expect_bit_identical_all() {
  for (double f : {0.0, 0.5, 0.9}) expect_bit_identical<Layer>(42 + static_cast<std::uint64_t>(10 * f), f);
}

using Relu = std::integral_constant<Activation, Activation::relu>;

TEST(DensePacket, CompiledPlantShapesMatchEigen) {
  expect_bit_identical_all<DenseF32<4, 64, Activation::relu>>();
  expect_bit_identical_all<DenseF32<5, 64, Activation::relu>>();
  expect_bit_identical_all<DenseF32<64, 64, Activation::relu>>();
  expect_bit_identical_all<DenseF32<64, 4, Activation::identity>>();
  expect_bit_identical_all<DenseF32<64, 1, Activation::tanh>>();
  expect_bit_identical_all<DenseF32<4, 1, Activation::identity>>();
  // The pendulum's (core/plants/pendulum/profile.hpp); 64 -> 3 stays Eigen's.
  expect_bit_identical_all<DenseF32<3, 64, Activation::relu>>();
  expect_bit_identical_all<DenseF32<64, 3, Activation::identity>>();
  expect_bit_identical_all<DenseF32<3, 1, Activation::identity>>();
}

TEST(DensePacket, OtherShapesMatchEigen) {
  expect_bit_identical_all<DenseF32<8, 16, Activation::relu>>();      // smallest matrix-vector depth
  expect_bit_identical_all<DenseF32<7, 8, Activation::identity>>();   // largest lazy depth
  expect_bit_identical_all<DenseF32<3, 12, Activation::relu>>();      // half packets
  expect_bit_identical_all<DenseF32<100, 12, Activation::tanh>>();    // two mask words, half packets
  expect_bit_identical_all<DenseF32<64, 256, Activation::relu>>();    // several register tiles
  expect_bit_identical_all<DenseF32<200, 128, Activation::relu>>();   // four mask words, tiles
  expect_bit_identical_all<DenseF32<130, 6, Activation::identity>>(); // no packet fits: Eigen's own path
  expect_bit_identical_all<DenseF32<16, 2, Activation::tanh>>();
}

// The sign of a zero result: Eigen's lazy product (In < 8) starts from the
// first product (W·(+0) = -0 for negative weights, kept by -0 + -0), its
// matrix-vector product from +0 (so the skipped terms change nothing).
template <int In>
void expect_zero_signs_as_eigen() {
  DenseF32<In, 8, Activation::identity> layer;
  layer.weight.setConstant(-1.0f);
  layer.bias.setConstant(-0.0f);
  typename decltype(layer)::InVec x;
  x.setZero();
  typename decltype(layer)::OutVec y;
  layer.forward(x, y);
  const auto expected = eigen_reference(layer, x);
  for (int o = 0; o < 8; ++o)
    EXPECT_EQ(std::bit_cast<std::uint32_t>(y[o]), std::bit_cast<std::uint32_t>(expected[o])) << In << " inputs, output " << o;
}

TEST(DensePacket, SignOfZeroResultsIsEigens) {
  expect_zero_signs_as_eigen<4>();   // Eigen: -0
  expect_zero_signs_as_eigen<16>();  // Eigen: +0
}

}  // namespace
}  // namespace imbrt
