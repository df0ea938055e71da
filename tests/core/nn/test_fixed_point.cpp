// Fixed-point path: integer helpers, tanh approximation bound, the int16
// dense kernel's exact semantics, fixed vs float accuracy, and saturation.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <random>

#include "core/blob/blob_reader.hpp"
#include "core/blob/load_network.hpp"
#include "core/plants/cartpole/profile.hpp"
#include "core/nn/dense.hpp"
#include "core/nn/fixed16.hpp"
#include "core/nn/tanh_q15.hpp"
#include "tests/core/blob/test_blob_builder.hpp"

namespace imbrt {
namespace {

using test::TestBlob;
using test::TestNetwork;

TEST(FixedHelpers, RoundingShiftIsRoundToNearestHalfUp) {
  std::mt19937_64 rng(11);
  std::uniform_int_distribution<std::int32_t> value(std::numeric_limits<std::int32_t>::min(),
                                                    std::numeric_limits<std::int32_t>::max());
  for (int n = 0; n < 20000; ++n) {
    const std::int32_t v = value(rng);
    const int shift = 1 + n % 30;
    const double expected = std::floor(static_cast<double>(v) / std::ldexp(1.0, shift) + 0.5);
    ASSERT_EQ(fx::rounding_shift(v, shift), static_cast<std::int64_t>(expected)) << v << " >> " << shift;
  }
  EXPECT_EQ(fx::rounding_shift(5, 1), 3);    // 2.5 -> 3
  EXPECT_EQ(fx::rounding_shift(-5, 1), -2);  // -2.5 -> -2 (half up)
  EXPECT_EQ(fx::rounding_shift(-7, 2), -2);  // -1.75 -> -2
  EXPECT_EQ(fx::rounding_shift(3, -4), 48);  // negative shift multiplies
}

// The kernels' 32-bit rounding shift must give rounding_shift's bits: every
// shift the kernels use (2..31), random values and the extremes.
TEST(FixedHelpers, FastRoundingShiftEqualsRoundingShift) {
  std::mt19937_64 rng(12);
  std::uniform_int_distribution<std::int32_t> value(std::numeric_limits<std::int32_t>::min(),
                                                    std::numeric_limits<std::int32_t>::max());
  constexpr std::int32_t kMin = std::numeric_limits<std::int32_t>::min();
  constexpr std::int32_t kMax = std::numeric_limits<std::int32_t>::max();
  for (int shift = 2; shift <= 31; ++shift) {
    for (std::int32_t v : {kMin, kMin + 1, -1, 0, 1, kMax - 1, kMax}) {
      ASSERT_EQ(fx::round_shift_fast(v, shift), fx::rounding_shift(v, shift)) << v << " >> " << shift;
    }
    for (int n = 0; n < 20000; ++n) {
      const std::int32_t v = value(rng);
      ASSERT_EQ(fx::round_shift_fast(v, shift), fx::rounding_shift(v, shift)) << v << " >> " << shift;
      // Ties: v an odd multiple of 2^(shift-1).
      const std::int32_t tie = static_cast<std::int32_t>((v >> shift) * (std::int64_t{1} << shift) +
                                                         (std::int64_t{1} << (shift - 1)));
      ASSERT_EQ(fx::round_shift_fast(tie, shift), fx::rounding_shift(tie, shift)) << tie << " >> " << shift;
    }
  }
}

TEST(FixedHelpers, CheapMultiplierFormsEqualTheReference) {
  // apply_saturate16 and half_step (mlp.hpp's normalisation) against
  // saturate16(apply()) / apply() for every shift the loader allows, random
  // operands and the clamp's edges.
  std::mt19937 rng(11);
  std::uniform_int_distribution<std::int32_t> any(std::numeric_limits<std::int32_t>::min(),
                                                  std::numeric_limits<std::int32_t>::max());
  std::uniform_int_distribution<std::int32_t> mantissa(1 << 30, std::numeric_limits<std::int32_t>::max());
  int clamped = 0;
  for (int shift = 1; shift <= 62; ++shift) {
    for (int n = 0; n < 4000; ++n) {
      const fx::QMultiplier q{n % 2 ? mantissa(rng) : -mantissa(rng), shift};
      // Mostly operands near the saturation edge of this multiplier, some anywhere.
      const double edge = 32767.0 * std::ldexp(1.0, shift) / std::abs(static_cast<double>(q.mantissa));
      const std::int32_t x = n % 4 == 0 ? any(rng)
                             : static_cast<std::int32_t>(std::clamp(edge * (n % 3 ? 1 : -1) + (n % 41) - 20, -2147483647.0, 2147483647.0));
      ASSERT_EQ(fx::apply_saturate16(q, x), fx::saturate16(q.apply(x))) << x << " · " << q.mantissa << " >> " << shift;
      ASSERT_EQ((q.half_step(x) + 1) >> 1, q.apply(x)) << x << " · " << q.mantissa << " >> " << shift;
      clamped += std::abs(q.apply(x)) > 32767;
    }
  }
  EXPECT_GT(clamped, 1000);  // the saturating branch was exercised
  EXPECT_EQ(fx::apply_saturate16(fx::QMultiplier{}, 12345), 0);  // never-loaded default
  EXPECT_EQ(fx::sub_saturate32(std::numeric_limits<std::int32_t>::min(), 1), std::numeric_limits<std::int32_t>::min());
  EXPECT_EQ(fx::sub_saturate32(std::numeric_limits<std::int32_t>::max(), -1), std::numeric_limits<std::int32_t>::max());
  EXPECT_EQ(fx::sub_saturate32(5, 7), -2);
}

TEST(FixedHelpers, SaturationIsSymmetricAndNeverWraps) {
  EXPECT_EQ(fx::rescale_to_16(std::numeric_limits<std::int32_t>::max(), 0), 32767);
  EXPECT_EQ(fx::rescale_to_16(std::numeric_limits<std::int32_t>::min(), 0), -32767);
  EXPECT_EQ(fx::rescale_to_16(40000, 0), 32767);
  EXPECT_EQ(fx::rescale_to_16(-40000 * 8, 3), -32767);
  EXPECT_EQ(fx::rescale_to_16(1000, -10), 32767);  // left shift saturates too
  EXPECT_EQ(fx::rescale_to_16(-1000, -4), -16000);
  EXPECT_EQ(fx::saturate32(std::int64_t{1} << 40), std::numeric_limits<std::int32_t>::max());
  EXPECT_EQ(fx::saturate32(-(std::int64_t{1} << 40)), std::numeric_limits<std::int32_t>::min());
}

TEST(TanhQ15, ErrorBoundHoldsForEveryInput) {
  double worst = 0;
  for (int v = -32768; v <= 32767; ++v) {
    const double approx = fx::tanh_q15(static_cast<std::int16_t>(v)) / 32768.0;
    worst = std::max(worst, std::abs(approx - std::tanh(v / 4096.0)));
  }
  std::printf("tanh_q15 worst error over all Q12 inputs: %.3g (%.2f LSB of Q15)\n", worst, worst * 32768);
  EXPECT_LE(worst, 2.0 / 32768.0);  // the bound documented in core/nn/tanh_q15.hpp
}

TEST(TanhQ15, OddMonotoneAndBounded) {
  std::int16_t previous = fx::tanh_q15(-32768);
  for (int v = -32767; v <= 32767; ++v) {
    const std::int16_t y = fx::tanh_q15(static_cast<std::int16_t>(v));
    ASSERT_GE(y, previous) << v;
    ASSERT_EQ(y, -fx::tanh_q15(static_cast<std::int16_t>(-v))) << v;
    ASSERT_LE(std::abs(int{y}), 32767);
    previous = y;
  }
  EXPECT_EQ(fx::tanh_q15(0), 0);
  EXPECT_EQ(fx::tanh_q15(32767), 32767);  // tanh(8) rounds to full scale
}

// Independent statement of the documented kernel semantics, in int64.
template <class Layer>
std::int16_t reference_output(const Layer& l, const typename Layer::InVec& x, int o, int in_frac, int w_frac,
                              int out_frac) {
  std::int64_t acc = l.bias[o];
  for (int i = 0; i < Layer::kIn; ++i) acc += std::int64_t{l.weight_at(o, i)} * x[i];
  const int pre_frac = Layer::kActivation == Activation::tanh ? 12 : out_frac;
  const int shift = in_frac + w_frac - pre_frac;
  const double scaled = std::floor(static_cast<double>(acc) * std::ldexp(1.0, -shift) + 0.5);
  const std::int64_t pre = static_cast<std::int64_t>(std::clamp(scaled, -32767.0, 32767.0));
  if (Layer::kActivation == Activation::relu) return static_cast<std::int16_t>(pre > 0 ? pre : 0);
  if (Layer::kActivation == Activation::identity) return static_cast<std::int16_t>(pre);
  const double t = fx::tanh_q15(static_cast<std::int16_t>(pre));
  return static_cast<std::int16_t>(std::floor(t * std::ldexp(1.0, out_frac - 15) + 0.5));
}

template <Activation Act>
void check_kernel_is_bit_exact(std::uint64_t seed) {
  using Layer = DenseT<Fixed16, 7, 5, Act>;
  std::mt19937_64 rng(seed);
  std::uniform_int_distribution<int> q(-32767, 32767), frac(0, 15), small(-1200, 1200), bias(-2000000, 2000000);
  for (int trial = 0; trial < 300; ++trial) {
    Layer l;
    for (int o = 0; o < 5; ++o)
      for (int i = 0; i < 7; ++i) l.set_weight(o, i, static_cast<std::int16_t>(trial % 3 == 0 ? q(rng) : small(rng)));
    for (auto& b : l.bias) b = bias(rng);
    const int in_frac = frac(rng), w_frac = frac(rng), out_frac = frac(rng);
    l.set_formats(in_frac, w_frac, out_frac);
    typename Layer::InVec x;
    for (auto& v : x) v = static_cast<std::int16_t>(q(rng));
    if (trial % 3 == 0) {  // respect the headroom rule the loader enforces
      for (auto& b : l.bias) b /= 64;
      for (int o = 0; o < 5; ++o)
        for (int i = 0; i < 7; ++i) l.set_weight(o, i, static_cast<std::int16_t>(l.weight_at(o, i) / 8));
    }
    typename Layer::OutVec y;
    l.forward(x, y);
    for (int o = 0; o < 5; ++o) ASSERT_EQ(y[o], reference_output(l, x, o, in_frac, w_frac, out_frac)) << trial;
  }
}

TEST(DenseFixed16, KernelMatchesDocumentedSemanticsBitForBit) {
  check_kernel_is_bit_exact<Activation::identity>(21);
  check_kernel_is_bit_exact<Activation::relu>(22);
  check_kernel_is_bit_exact<Activation::tanh>(23);
}

// Derived error bound of the quantised network against exact arithmetic, for
// one input p, by first-order interval propagation along the double-precision
// forward pass (z = pre-activation, x = activation, e = bound on |x_fixed - x|):
//   e_0,i = 2^-(f_in+1) + 2^-16·|s_i| + 2^-30·|x_0,i|       input rounding (Q16.16, multiplier, Q)
//   d_o   = sum_i |w_oi|·e_i + |dw_oi|·(|x_i| + e_i) + |db_o| + 2^-(f_pre+1)
//   ReLU: e_o = 0 if z_o + d_o <= 0 (surely inactive), else d_o
//   tanh: e_o = sech^2(max(0, |z_o| - d_o))·d_o + 2/32768 + 2^-(f_out+1) (if f_out < 15)
//   identity: e_o = d_o
//   output: |output_scale|·e + 2^-15 + 1e-6·(1 + |y|)       Q16.16 roundings, float conversion
// dw, db are the weights' and biases' actual rounding errors. Valid while
// nothing saturates inside the network, which the quantizer's margin gives.
std::vector<double> derived_error_bound(const TestNetwork& f, const TestNetwork& q, const std::vector<float>& p) {
  std::vector<double> x(f.input_dim()), e(f.input_dim());
  for (int i = 0; i < f.input_dim(); ++i) {
    x[i] = (double{p[i]} - f.input_offset[i]) * double{f.input_scale[i]};
    e[i] = std::ldexp(1.0, -(q.input_frac_bits + 1)) + std::ldexp(std::abs(double{f.input_scale[i]}), -16) +
           std::ldexp(std::abs(x[i]), -30);
  }
  int in_frac = q.input_frac_bits;
  for (std::size_t k = 0; k < f.layers.size(); ++k) {
    const auto& lf = f.layers[k];
    const auto& lq = q.layers[k];
    const bool is_tanh = lf.activation == Activation::tanh;
    const int pre_frac = is_tanh ? 12 : lq.output_frac_bits;
    std::vector<double> nx(lf.out), ne(lf.out);
    for (int o = 0; o < lf.out; ++o) {
      double z = lf.bias[o];
      double d = std::abs(lf.bias[o] - std::ldexp(static_cast<double>(lq.bias_q[o]), -(in_frac + lq.weight_frac_bits)));
      for (int i = 0; i < lf.in; ++i) {
        const double w = lf.weight[o * lf.in + i];
        const double dw = std::abs(w - std::ldexp(static_cast<double>(lq.weight_q[o * lf.in + i]), -lq.weight_frac_bits));
        z += w * x[i];
        d += std::abs(w) * e[i] + dw * (std::abs(x[i]) + e[i]);
      }
      d += std::ldexp(1.0, -(pre_frac + 1));
      if (lf.activation == Activation::relu) {
        nx[o] = std::max(z, 0.0);
        ne[o] = z + d <= 0 ? 0.0 : d;
      } else if (is_tanh) {
        const double c = std::cosh(std::max(0.0, std::abs(z) - d));
        nx[o] = std::tanh(z);
        ne[o] = d / (c * c) + 2.0 / 32768.0 + (lq.output_frac_bits < 15 ? std::ldexp(1.0, -(lq.output_frac_bits + 1)) : 0.0);
      } else {
        nx[o] = z;
        ne[o] = d;
      }
    }
    x = nx, e = ne;
    in_frac = lq.output_frac_bits;
  }
  for (int j = 0; j < f.output_dim(); ++j) {
    const double y = x[j] * f.output_scale[j] + f.output_offset[j];
    e[j] = std::abs(double{f.output_scale[j]}) * e[j] + std::ldexp(1.0, -15) + 1e-6 * (1.0 + std::abs(y));
  }
  return e;
}

template <class FloatModel, class FixedModel>
void compare_fixed_with_float(Role role, std::uint64_t seed, double criterion_fraction) {
  const TestBlob fb = test::cartpole_float_blob(seed);
  const TestBlob qb = test::cartpole_fixed_blob(seed);
  const auto fbytes = test::encode(fb), qbytes = test::encode(qb);
  BlobView fview, qview;
  ASSERT_EQ(parse_blob(test::as_span(fbytes), fview), Status::ok);
  ASSERT_EQ(parse_blob(test::as_span(qbytes), qview), Status::ok);
  static FloatModel fm;
  static FixedModel qm;
  ASSERT_EQ(load_network(fview, role, fm), Status::ok);
  ASSERT_EQ(load_network(qview, role, qm), Status::ok);
  const int net_index = role == Role::actor ? 0 : role == Role::ve ? 1 : 2;
  const TestNetwork& fnet = fb.networks[net_index];
  const TestNetwork& qnet = qb.networks[net_index];

  std::mt19937_64 rng(seed + 100);
  constexpr int kOut = FloatModel::kOut;
  std::vector<double> worst(kOut, 0.0), worst_bound(kOut, 0.0), out_min(kOut, 1e30), out_max(kOut, -1e30);
  for (int n = 0; n < 10000; ++n) {
    const auto p = test::random_physical_input(fnet, rng);
    std::array<float, FloatModel::kIn> in{};
    std::copy(p.begin(), p.end(), in.begin());
    std::array<float, kOut> yf{}, yq{};
    fm.forward(in, yf);
    qm.forward(in, yq);
    const auto bound = derived_error_bound(fnet, qnet, p);
    for (int j = 0; j < kOut; ++j) {
      const double err = std::abs(double{yf[j]} - double{yq[j]});
      // 1e-5: the float model's own rounding, since the bound is against exact arithmetic.
      ASSERT_LE(err, bound[j] + 1e-5) << "the derived bound is violated at input " << n << ", output " << j;
      worst[j] = std::max(worst[j], err);
      worst_bound[j] = std::max(worst_bound[j], bound[j]);
      const double delta = double{yf[j]} - (fnet.residual ? p[j] : 0.0f);
      out_min[j] = std::min(out_min[j], delta);
      out_max[j] = std::max(out_max[j], delta);
    }
  }
  for (int j = 0; j < kOut; ++j) {
    // Actor: the action range is [-1, 1]. VE: the range of the predicted change.
    const double range = role == Role::actor ? 2.0 : out_max[j] - out_min[j];
    std::printf("role %d output %d: worst |fixed - float| = %.3g (%.3f %% of range %.3g), worst derived bound %.3g (%.2f %%)\n",
                static_cast<int>(role), j, worst[j], 100.0 * worst[j] / range, range, worst_bound[j],
                100.0 * worst_bound[j] / range);
    EXPECT_LT(worst[j], criterion_fraction * range);
    if (role == Role::actor) {
      EXPECT_LT(worst_bound[j], criterion_fraction * range) << "derived bound above 1 % of the action range";
    }
  }
}

TEST(FixedVsFloat, ActorWorstActionErrorBelowOnePercentOfRange) {
  compare_fixed_with_float<CartpoleActor<float>, CartpoleActor<Fixed16>>(Role::actor, 31, 0.01);
}

TEST(FixedVsFloat, VeWorstErrorBelowOnePercentOfDeltaRange) {
  compare_fixed_with_float<CartpoleVe<float>, CartpoleVe<Fixed16>>(Role::ve, 32, 0.01);
}

TEST(FixedVsFloat, FallbackWorstErrorBelowOnePercentOfRange) {
  compare_fixed_with_float<CartpoleFallback<float>, CartpoleFallback<Fixed16>>(Role::fallback, 33, 0.01);
}

TEST(FixedSaturation, ExtremeInputsGiveBoundedActions) {
  const auto bytes = test::encode(test::cartpole_fixed_blob(41));
  BlobView view;
  ASSERT_EQ(parse_blob(test::as_span(bytes), view), Status::ok);
  static CartpoleActor<Fixed16> actor;
  ASSERT_EQ(load_network(view, Role::actor, actor), Status::ok);
  const float inf = std::numeric_limits<float>::infinity();
  const float extremes[] = {0.0f, 1e3f, -1e3f, 3.3e4f, -3.3e4f, 1e30f, -1e30f, inf, -inf, std::nanf("")};
  for (float a : extremes)
    for (float b : extremes) {
      std::array<float, 4> in{a, b, -a, b};
      std::array<float, 1> out{};
      actor.forward(in, out);
      EXPECT_TRUE(std::isfinite(out[0]));
      EXPECT_LE(std::abs(out[0]), 1.0f);
    }
  const std::int32_t big = std::numeric_limits<std::int32_t>::max(), small = std::numeric_limits<std::int32_t>::min();
  std::array<std::int32_t, 1> out{};
  actor.forward_q16({big, small, big, small}, out);
  EXPECT_LE(std::abs(out[0]), 65536);
}

// A positive-gain linear network must stay monotone all the way to its
// saturated maximum: wrap-around would show as a jump to negative values.
TEST(FixedSaturation, PositiveGainIsMonotoneUpToSaturation) {
  TestBlob blob;
  blob.number_type = NumberType::fixed16;
  TestNetwork n;
  n.role = Role::fallback;
  n.input_frac_bits = 12;
  n.input_offset = {0, 0, 0, 0}, n.input_scale = {1, 1, 1, 1};
  n.output_scale = {4.0f}, n.output_offset = {0.5f};
  test::TestLayer l;
  l.in = 4, l.out = 1, l.weight_frac_bits = 14, l.output_frac_bits = 12;  // range ±8 < 15
  l.weight_q = {16384, 8192, 4096, 2048};  // 1, 0.5, 0.25, 0.125
  l.bias_q = {1 << 20};
  n.layers = {l};
  blob.networks = {n};
  const auto bytes = test::encode(blob);
  BlobView view;
  ASSERT_EQ(parse_blob(test::as_span(bytes), view), Status::ok);
  CartpoleFallback<Fixed16> fb;
  ASSERT_EQ(load_network(view, Role::fallback, fb), Status::ok);
  std::int32_t previous = std::numeric_limits<std::int32_t>::min();
  for (double x = -40000; x <= 40000; x += 7.3) {
    const std::int32_t xq = fx::saturate32(static_cast<std::int64_t>(x * 65536));
    std::array<std::int32_t, 1> y{};
    fb.forward_q16({xq, xq, xq, xq}, y);
    ASSERT_GE(y[0], previous) << x;
    previous = y[0];
  }
  // The layer saturates at +32767 in Q12; physical = y · 4 + 0.5, in Q16.16.
  EXPECT_EQ(previous, static_cast<std::int32_t>(32767LL * 4 * 16 + 32768));
}

TEST(FixedSaturation, ResidualAddSaturatesInsteadOfWrapping) {
  TestBlob blob;
  blob.number_type = NumberType::fixed16;
  TestNetwork n;
  n.role = Role::ve;
  n.residual = true;
  n.input_frac_bits = 8;
  n.input_offset = {0}, n.input_scale = {1};
  n.output_scale = {1}, n.output_offset = {100.0f};
  test::TestLayer l;
  l.in = 1, l.out = 1, l.weight_frac_bits = 8, l.output_frac_bits = 8;
  l.weight_q = {256};
  l.bias_q = {0};
  n.layers = {l};
  blob.networks = {n};
  const auto bytes = test::encode(blob);
  BlobView view;
  ASSERT_EQ(parse_blob(test::as_span(bytes), view), Status::ok);
  ResidualMlpT<Fixed16, DenseT<Fixed16, 1, 1, Activation::identity>> ve;
  ASSERT_EQ(load_network(view, Role::ve, ve), Status::ok);
  std::array<std::int32_t, 1> y{};
  ve.forward_q16({std::numeric_limits<std::int32_t>::max() - 5}, y);
  EXPECT_EQ(y[0], std::numeric_limits<std::int32_t>::max());
  ve.forward_q16({std::numeric_limits<std::int32_t>::min()}, y);
  EXPECT_LT(y[0], -(std::int64_t{1} << 30));  // x + 128·... + 100, still very negative
  ve.forward_q16({3 << 16}, y);                 // 3 + 3 + 100
  EXPECT_EQ(y[0], 106 << 16);
}

}  // namespace
}  // namespace imbrt
