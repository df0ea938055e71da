// The fixed-point semantics of docs/blob-format.md, implemented here from the
// page alone (nothing from core/nn is used by the reference), against core's
// implementation bit for bit: the tanh_q15 table and interpolation, Q16.16
// conversion of floats, load-time offsets and multipliers, and whole networks
// through both entry points. If the page and the code ever disagree, this fails.
#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <memory>
#include <random>
#include <utility>
#include <vector>

#include "core/blob/blob_reader.hpp"
#include "core/base/crc32.hpp"
#include "core/blob/load_network.hpp"
#include "core/plants/cartpole/profile.hpp"
#include "core/nn/tanh_q15.hpp"
#include "tests/core/blob/test_blob_builder.hpp"

namespace imbrt {
namespace {

// ---- the page's definitions ("Operations used below" …) ------------------

std::int64_t round_shift(std::int64_t v, int s) {
  if (s > 0) return (v + (std::int64_t{1} << (s - 1))) >> s;
  return v * (std::int64_t{1} << -s);
}
std::int64_t sat16(std::int64_t v) { return v > 32767 ? 32767 : (v < -32767 ? -32767 : v); }
std::int64_t sat32(std::int64_t v) {
  const std::int64_t lo = -(std::int64_t{1} << 31), hi = (std::int64_t{1} << 31) - 1;
  return v > hi ? hi : (v < lo ? lo : v);
}

std::vector<std::int64_t> spec_tanh_table() {
  std::vector<std::int64_t> t(513);
  for (int k = 0; k <= 512; ++k) t[k] = std::min<std::int64_t>(32767, std::floor(std::tanh(k / 64.0) * 32768 + 0.5));
  return t;
}

std::int64_t spec_tanh_q15(std::int64_t x) {
  static const auto T = spec_tanh_table();
  const std::int64_t a = x < 0 ? -x : x;
  const std::int64_t idx = a >> 6;
  const std::int64_t y = idx >= 512 ? T[512] : T[idx] + (((T[idx + 1] - T[idx]) * (a & 63) + 32) >> 6);
  return x < 0 ? -y : y;
}

std::int64_t spec_q16_from_float(float v) {
  if (std::isnan(v)) return 0;
  if (v >= 32768.0f) return (std::int64_t{1} << 31) - 1;
  if (v <= -32768.0f) return -((std::int64_t{1} << 31) - 1);
  return std::llround(static_cast<double>(v) * 65536.0);
}

struct SpecMultiplier {
  bool ok = false;
  std::int64_t m = 0;
  int s = 0;
  std::int64_t apply(std::int64_t v) const { return round_shift(v * m, s); }
};

SpecMultiplier spec_multiplier(double r) {
  int e = 0;
  const double f = std::frexp(r, &e);
  SpecMultiplier q{true, static_cast<std::int64_t>(f * 2147483648.0), 31 - e};
  if (q.s < 1) return {};
  if (q.s > 62) {
    q.m = q.s - 62 >= 32 ? 0 : round_shift(q.m, q.s - 62);
    q.s = 62;
    if (q.m == 0) return {};
  }
  return q;
}

// A fixed-point network of the builder, evaluated per "The whole network".
struct SpecNetwork {
  const test::TestNetwork& net;
  std::vector<std::int64_t> in_offset, out_offset;
  std::vector<SpecMultiplier> in_mult, out_mult;

  explicit SpecNetwork(const test::TestNetwork& n) : net(n) {
    const int last_frac = n.layers.back().output_frac_bits;
    for (int i = 0; i < n.input_dim(); ++i) {
      in_offset.push_back(std::llround(static_cast<double>(n.input_offset[i]) * 65536.0));
      in_mult.push_back(spec_multiplier(static_cast<double>(n.input_scale[i]) * std::ldexp(1.0, n.input_frac_bits - 16)));
    }
    for (int j = 0; j < n.output_dim(); ++j) {
      out_offset.push_back(std::llround(static_cast<double>(n.output_offset[j]) * 65536.0));
      out_mult.push_back(spec_multiplier(static_cast<double>(n.output_scale[j]) * std::ldexp(1.0, 16 - last_frac)));
    }
  }

  std::vector<std::int64_t> layer(const test::TestLayer& l, int in_frac, const std::vector<std::int64_t>& x) const {
    const bool tanh = l.activation == Activation::tanh;
    const int pre_f = tanh ? 12 : l.output_frac_bits;
    std::vector<std::int64_t> y(l.out);
    for (int o = 0; o < l.out; ++o) {
      std::int64_t acc = l.bias_q[o];
      for (int i = 0; i < l.in; ++i) acc += std::int64_t{l.weight_q[o * l.in + i]} * x[i];
      const std::int64_t pre = sat16(round_shift(acc, in_frac + l.weight_frac_bits - pre_f));
      if (l.activation == Activation::relu) {
        y[o] = pre > 0 ? pre : 0;
      } else if (tanh) {
        y[o] = sat16(round_shift(spec_tanh_q15(pre), 15 - l.output_frac_bits));
      } else {
        y[o] = pre;
      }
    }
    return y;
  }

  std::vector<std::int64_t> forward_q16(const std::vector<std::int64_t>& physical) const {
    std::vector<std::int64_t> x(net.input_dim());
    for (int i = 0; i < net.input_dim(); ++i) x[i] = sat16(in_mult[i].apply(sat32(physical[i] - in_offset[i])));
    int in_frac = net.input_frac_bits;
    for (const auto& l : net.layers) {
      x = layer(l, in_frac, x);
      in_frac = l.output_frac_bits;
    }
    std::vector<std::int64_t> out(net.output_dim());
    for (int j = 0; j < net.output_dim(); ++j)
      out[j] = sat32(out_mult[j].apply(x[j]) + out_offset[j] + (net.residual ? physical[j] : 0));
    return out;
  }
};

// ---- the checks ------------------------------------------------------------

TEST(BlobFormatSpec, TanhTableMatchesThePageAndItsCheckValues) {
  const auto T = spec_tanh_table();
  std::vector<std::uint8_t> le;
  for (int k = 0; k <= 512; ++k) {
    ASSERT_EQ(fx::detail::kTanhTable[k], T[k]) << "knot " << k;
    le.push_back(static_cast<std::uint8_t>(T[k] & 0xFF));
    le.push_back(static_cast<std::uint8_t>((T[k] >> 8) & 0xFF));
  }
  EXPECT_EQ(crc32(std::as_bytes(std::span<const std::uint8_t>(le))), 0x032B51F8u);  // the page's check value
  // Every knot is far from a rounding boundary, so binary64 tanh is enough.
  for (int k = 0; k <= 512; ++k) {
    const double v = std::tanh(k / 64.0) * 32768 + 0.5;
    EXPECT_GT(std::min(v - std::floor(v), std::ceil(v) - v), 3.9e-4) << "knot " << k;
  }
}

TEST(BlobFormatSpec, TanhQ15MatchesThePageForEveryInput) {
  for (int v = -32768; v <= 32767; ++v)
    ASSERT_EQ(fx::tanh_q15(static_cast<std::int16_t>(v)), spec_tanh_q15(v)) << v;
}

TEST(BlobFormatSpec, FloatToQ16RoundsTiesAwayFromZeroAndSaturatesSymmetrically) {
  const float inf = std::numeric_limits<float>::infinity();
  const float cases[] = {0.0f, -0.0f, 0.5f / 65536, -0.5f / 65536, 1.5f / 65536, -1.5f / 65536,
                         std::nextafter(0.5f, 0.0f) / 65536,  // 0.49999997 LSB: rounds to 0, not 1
                         128.0f + 1.0f / 65536, -(128.0f + 1.0f / 65536),  // odd LSB at 2^23: kept, not made even
                         255.99998f, 32767.998f, 32768.0f, -32768.0f, 1e9f, -1e9f, inf, -inf,
                         std::numeric_limits<float>::quiet_NaN(), std::numeric_limits<float>::denorm_min()};
  for (float v : cases) EXPECT_EQ(fx::q16_from_float(v), spec_q16_from_float(v)) << v;
  std::mt19937 rng(7);
  for (int n = 0; n < 2'000'000; ++n) {
    const float v = std::bit_cast<float>(static_cast<std::uint32_t>(rng()));
    ASSERT_EQ(fx::q16_from_float(v), spec_q16_from_float(v)) << v;
    const float w = std::ldexp(static_cast<float>(static_cast<std::int32_t>(rng())) + 0.5f, -16 - static_cast<int>(rng() % 8));
    ASSERT_EQ(fx::q16_from_float(w), spec_q16_from_float(w)) << w;  // many exact ties
  }
}

template <class Model>
void expect_network_matches_spec(const test::TestNetwork& net, const BlobView& view, Role role, std::mt19937_64& rng) {
  auto model = std::make_unique<Model>();
  ASSERT_EQ(load_network(view, role, *model), Status::ok);
  const SpecNetwork spec(net);
  for (const auto& m : spec.in_mult) ASSERT_TRUE(m.ok);
  for (const auto& m : spec.out_mult) ASSERT_TRUE(m.ok);
  std::uniform_int_distribution<int> pick(0, 9);
  std::normal_distribution<float> wide(0.0f, 1.0f);
  const std::int32_t extremes[] = {std::numeric_limits<std::int32_t>::max(), std::numeric_limits<std::int32_t>::min(),
                                   -std::numeric_limits<std::int32_t>::max(), 0, 1, -1};
  for (int n = 0; n < 1500; ++n) {
    std::array<std::int32_t, Model::kIn> q{};
    std::array<float, Model::kIn> f{};
    const auto physical = test::random_physical_input(net, rng);
    for (int i = 0; i < Model::kIn; ++i) {
      const int p = pick(rng);
      f[i] = p < 6 ? physical[i] : (p < 9 ? wide(rng) * 1e3f : std::bit_cast<float>(static_cast<std::uint32_t>(rng())));
      q[i] = p == 9 ? extremes[rng() % 6] : fx::q16_from_float(f[i]);
    }
    std::array<std::int32_t, Model::kOut> got{};
    model->forward_q16(q, got);
    const auto want = spec.forward_q16(std::vector<std::int64_t>(q.begin(), q.end()));
    for (int j = 0; j < Model::kOut; ++j) ASSERT_EQ(got[j], want[j]) << "input " << n << " output " << j;

    std::array<float, Model::kOut> got_f{};
    model->forward(f, got_f);
    std::vector<std::int64_t> fq;
    for (float v : f) fq.push_back(spec_q16_from_float(v));
    const auto want_f = spec.forward_q16(fq);
    for (int j = 0; j < Model::kOut; ++j)
      ASSERT_EQ(std::bit_cast<std::uint32_t>(got_f[j]),
                std::bit_cast<std::uint32_t>(static_cast<float>(static_cast<std::int32_t>(want_f[j])) * 0x1p-16f))
          << "float entry, input " << n << " output " << j;
  }
}

TEST(BlobFormatSpec, WholeFixedPointNetworksMatchThePageBitForBit) {
  for (std::uint64_t seed : {1u, 2u, 3u}) {
    const test::TestBlob blob = test::cartpole_fixed_blob(seed);
    const test::Bytes bytes = test::encode(blob);
    BlobView view;
    ASSERT_EQ(parse_blob(test::as_span(bytes), view), Status::ok);
    std::mt19937_64 rng(seed);
    expect_network_matches_spec<CartpoleActor<Fixed16>>(blob.networks[0], view, Role::actor, rng);
    expect_network_matches_spec<CartpoleVe<Fixed16>>(blob.networks[1], view, Role::ve, rng);
    expect_network_matches_spec<CartpoleFallback<Fixed16>>(blob.networks[2], view, Role::fallback, rng);
  }
}

TEST(BlobFormatSpec, LoadTimeMultipliersFollowThePage) {
  // core refuses exactly the factors the page refuses (r = scale · 2^exp2).
  const std::pair<float, int> factors[] = {{1.0f, 29},  {0x1.fffffep0f, 29}, {1.0f, 30},     {-1.0f, 30},
                                           {1.0f, -63}, {1.0f, -64},         {1.5f, -64},    {1.0f, -94},
                                           {1.0f, -95}, {1e-30f, 0},         {0.75f, 0},     {0x1p-149f, 16},
                                           {0x1p-149f, -16}, {-0x1.8p-140f, 0}, {3.4e38f, -100}};
  for (const auto& [scale, exp2] : factors) {
    fx::QMultiplier got;
    const bool ok = fx::make_multiplier(scale, exp2, got);
    const SpecMultiplier want = spec_multiplier(static_cast<double>(scale) * std::ldexp(1.0, exp2));
    ASSERT_EQ(ok, want.ok) << scale << " * 2^" << exp2;
    if (ok) {
      EXPECT_EQ(got.mantissa, want.m) << scale << " * 2^" << exp2;
      EXPECT_EQ(got.shift, want.s) << scale << " * 2^" << exp2;
    }
  }
}

// The loader computes multipliers and offsets from the f32 bits in integers
// (no soft double on the target); the page computes them in binary64. Random
// bit patterns (normal, subnormal, both signs) and the loader's exponent range.
TEST(BlobFormatSpec, IntegerLoadTimeConversionEqualsBinary64) {
  std::mt19937 rng(11);
  for (int n = 0; n < 400000; ++n) {
    std::uint32_t bits = rng();
    if (n % 4 == 1) bits &= 0x807FFFFFu;                               // subnormals and zeros
    if (n % 4 == 2) bits = (bits & 0x80FFFFFFu) | (0x3Fu << 24);       // near 1
    if (n % 4 == 3) bits = (bits & 0x81FFFFFFu) | (0x46u << 24);       // near ±32768
    const float v = std::bit_cast<float>(bits);
    if (!std::isfinite(v)) continue;
    const int exp2 = static_cast<int>(rng() % 33) - 16;
    fx::QMultiplier got;
    const SpecMultiplier want = v == 0.0f ? SpecMultiplier{} : spec_multiplier(static_cast<double>(v) * std::ldexp(1.0, exp2));
    ASSERT_EQ(fx::make_multiplier(v, exp2, got), want.ok) << v << " * 2^" << exp2;
    if (want.ok) {
      ASSERT_EQ(got.mantissa, want.m) << v << " * 2^" << exp2;
      ASSERT_EQ(got.shift, want.s) << v << " * 2^" << exp2;
    }
    std::int32_t q = 0;
    const bool in_range = v < 32768.0f && v > -32768.0f;
    ASSERT_EQ(fx::make_q16(v, q), in_range) << v;
    if (in_range) {
      ASSERT_EQ(q, std::llround(static_cast<double>(v) * 65536.0)) << v;
    }
  }
  std::int32_t q = 0;
  EXPECT_FALSE(fx::make_q16(std::numeric_limits<float>::infinity(), q));
  EXPECT_FALSE(fx::make_q16(std::numeric_limits<float>::quiet_NaN(), q));
  ASSERT_TRUE(fx::make_q16(0x1.fffffep14f, q));
  EXPECT_EQ(q, std::llround(0x1.fffffep14 * 65536.0));
  ASSERT_TRUE(fx::make_q16(-0x1p-17f, q));  // -0.5 LSB: ties away from zero
  EXPECT_EQ(q, -1);
}

}  // namespace
}  // namespace imbrt
