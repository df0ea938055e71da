// Weights read in place (DenseViewT, format v2): the v2 layout as an
// independent encoder writes it, bit-identical Fixed16 outputs and matching
// float outputs against the copying models, and every refusal of a bind
// (v1 blob, misaligned start, non-zero padding) leaving the bound model as it was.
#include <gtest/gtest.h>

#include <cstring>
#include <random>

#include "core/blob/blob_reader.hpp"
#include "core/blob/load_network.hpp"
#include "core/plants/cartpole/runtime.hpp"
#include "tests/core/blob/test_blob_builder.hpp"

namespace imbrt {
namespace {

using test::Bytes;
using test::TestBlob;

TestBlob v2(TestBlob t) {
  t.format_version = 2;
  return t;
}

// A copy of `bytes` starting `offset` bytes past an 8-aligned address.
struct Placed {
  std::vector<std::uint64_t> storage;
  std::span<const std::byte> bytes;
  Placed(const Bytes& b, std::size_t offset) : storage((b.size() + offset + 7) / 8 + 1) {
    auto* base = reinterpret_cast<std::byte*>(storage.data()) + offset;
    std::memcpy(base, b.data(), b.size());
    bytes = {base, b.size()};
  }
};

bool inside(const void* p, std::span<const std::byte> blob) {
  const auto* b = static_cast<const std::byte*>(p);
  return b >= blob.data() && b < blob.data() + blob.size();
}

TEST(InPlace, V2ArraysAreAlignedAndInt16RowsPaddedWithZeros) {
  for (const TestBlob& t : {v2(test::cartpole_float_blob(3)), v2(test::cartpole_fixed_blob(3))}) {
    const Placed p(test::encode(t), 0);
    BlobView view;
    ASSERT_EQ(parse_blob(p.bytes, view), Status::ok);
    EXPECT_EQ(view.format_version, 2);
    const bool fixed = t.number_type == NumberType::fixed16;
    for (int k = 0; k < view.network_count; ++k) {
      const NetworkView& n = view.networks[k];
      for (auto s : {n.input_offset, n.input_scale, n.output_scale, n.output_offset})
        EXPECT_EQ((s.data() - p.bytes.data()) % 8, 0);
      for (int l = 0; l < n.layer_count; ++l) {
        const LayerView& lv = n.layers[l];
        EXPECT_EQ((lv.weight.data() - p.bytes.data()) % 8, 0);
        EXPECT_EQ((lv.bias.data() - p.bytes.data()) % 8, 0);
        EXPECT_EQ(lv.row_stride, fixed ? (lv.in + 3) / 4 * 4 : lv.in);
        const auto& want = t.networks[k].layers[l];
        for (int o = 0; o < lv.out; ++o)
          for (int i = 0; i < lv.row_stride; ++i) {
            const std::size_t at = static_cast<std::size_t>(o) * lv.row_stride + i;
            if (!fixed) {
              ASSERT_EQ(le::f32_at(lv.weight, at), want.weight[static_cast<std::size_t>(o) * lv.in + i]);
            } else {
              ASSERT_EQ(le::i16_at(lv.weight, at), i < lv.in ? want.weight_q[static_cast<std::size_t>(o) * lv.in + i] : 0);
            }
          }
      }
    }
  }
}

TEST(InPlace, Fixed16OutputsEqualTheCopiedModelsBitForBit) {
  const Placed v1(test::encode(test::cartpole_fixed_blob(4)), 0);
  const Placed p(test::encode(v2(test::cartpole_fixed_blob(4))), 0);
  static CartpoleNetworks<Fixed16> copied, copied_v1;
  static CartpoleNetworksInPlace<Fixed16> in_place;
  ASSERT_EQ(load_cartpole_networks(p.bytes, copied), Status::ok);
  ASSERT_EQ(load_cartpole_networks(v1.bytes, copied_v1), Status::ok);
  ASSERT_EQ(load_cartpole_networks(p.bytes, in_place), Status::ok);
  EXPECT_TRUE(inside(std::get<1>(in_place.actor.layers).weight, p.bytes));
  std::mt19937_64 rng(5);
  std::uniform_int_distribution<std::int32_t> q16(-3 * 65536, 3 * 65536);
  for (int trial = 0; trial < 500; ++trial) {
    std::array<std::int32_t, 4> s{};
    std::array<std::int32_t, 5> sa{};
    for (auto& v : s) v = q16(rng);
    for (auto& v : sa) v = q16(rng);
    std::array<std::int32_t, 1> a0{}, a1{}, a2{}, f0{}, f1{};
    std::array<std::int32_t, 4> v0{}, v1o{}, v2o{};
    copied.actor.forward_q16(s, a0);
    copied_v1.actor.forward_q16(s, a1);
    in_place.actor.forward_q16(s, a2);
    copied.ve.forward_q16(sa, v0);
    copied_v1.ve.forward_q16(sa, v1o);
    in_place.ve.forward_q16(sa, v2o);
    copied.fallback.forward_q16(s, f0);
    in_place.fallback.forward_q16(s, f1);
    ASSERT_EQ(a0, a2);
    ASSERT_EQ(a1, a2);  // v1 and v2 of the same contents give the same bits
    ASSERT_EQ(v0, v2o);
    ASSERT_EQ(v1o, v2o);
    ASSERT_EQ(f0, f1);
  }
}

TEST(InPlace, FloatOutputsMatchTheCopiedModels) {
  const Placed p(test::encode(v2(test::cartpole_float_blob(6))), 0);
  static CartpoleNetworks<float> copied;
  static CartpoleNetworksInPlace<float> in_place;
  ASSERT_EQ(load_cartpole_networks(p.bytes, copied), Status::ok);
  ASSERT_EQ(load_cartpole_networks(p.bytes, in_place), Status::ok);
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  for (int trial = 0; trial < 500; ++trial) {
    std::array<float, 4> s{};
    std::array<float, 5> sa{};
    for (auto& v : s) v = u(rng);
    for (auto& v : sa) v = u(rng);
    std::array<float, 1> a0{}, a1{};
    std::array<float, 4> v0{}, v1{};
    copied.actor.forward(s, a0);
    in_place.actor.forward(s, a1);
    copied.ve.forward(sa, v0);
    in_place.ve.forward(sa, v1);
    // The summation order may differ (column- vs row-major), not the result beyond rounding.
    ASSERT_NEAR(a0[0], a1[0], 1e-5f * (1.0f + std::abs(a0[0])));
    for (int j = 0; j < 4; ++j) ASSERT_NEAR(v0[j], v1[j], 1e-5f * (1.0f + std::abs(v0[j])));
  }
}

// The bound model keeps its blob and its outputs after any refused bind.
template <class S>
void expect_refused_bind_keeps_model(std::span<const std::byte> refused, Status want) {
  static const Placed good(test::encode(v2(std::is_same_v<S, float> ? test::cartpole_float_blob(8)
                                                                     : test::cartpole_fixed_blob(8))),
                           0);
  static CartpoleNetworksInPlace<S> nets;
  ASSERT_EQ(load_cartpole_networks(good.bytes, nets), Status::ok);
  const std::array<float, 4> s{0.1f, -0.2f, 0.03f, 0.1f};
  std::array<float, 1> before{}, after{};
  nets.actor.forward(s, before);
  EXPECT_EQ(load_cartpole_networks(refused, nets), want);
  nets.actor.forward(s, after);
  EXPECT_EQ(before, after);
  EXPECT_TRUE(inside(std::get<0>(nets.actor.layers).weight, good.bytes));
  EXPECT_TRUE(inside(std::get<2>(nets.ve.layers).bias, good.bytes));
}

TEST(InPlace, AV1BlobIsCopyLoadableButRefusedInPlace) {
  for (bool fixed : {false, true}) {
    const Placed p(test::encode(fixed ? test::cartpole_fixed_blob(9) : test::cartpole_float_blob(9)), 0);
    if (fixed) {
      static CartpoleNetworks<Fixed16> copied;
      EXPECT_EQ(load_cartpole_networks(p.bytes, copied), Status::ok);
      expect_refused_bind_keeps_model<Fixed16>(p.bytes, Status::needs_v2_layout);
    } else {
      static CartpoleNetworks<float> copied;
      EXPECT_EQ(load_cartpole_networks(p.bytes, copied), Status::ok);
      expect_refused_bind_keeps_model<float>(p.bytes, Status::needs_v2_layout);
    }
  }
}

TEST(InPlace, AMisalignedBlobIsRefusedInPlaceButCopyLoadable) {
  const Bytes b = test::encode(v2(test::cartpole_fixed_blob(10)));
  for (std::size_t offset : {1u, 2u, 4u, 6u}) {
    const Placed p(b, offset);
    BlobSummary summary;
    EXPECT_EQ(validate_blob(p.bytes, summary), Status::ok) << offset;
    static CartpoleNetworks<Fixed16> copied;
    EXPECT_EQ(load_cartpole_networks(p.bytes, copied), Status::ok) << offset;
    expect_refused_bind_keeps_model<Fixed16>(p.bytes, Status::misaligned_blob);
  }
  const Bytes f = test::encode(v2(test::cartpole_float_blob(10)));
  expect_refused_bind_keeps_model<float>(Placed(f, 4).bytes, Status::misaligned_blob);
}

TEST(InPlace, NonZeroPaddingIsRefused) {
  const TestBlob t = v2(test::cartpole_fixed_blob(11));
  const Bytes good = test::encode(t);
  // The VE (record 1) has 5 inputs: its input_offset array (20 bytes) ends in
  // 4 bytes of padding, and its first layer's rows of 5 weights in 3 zero weights.
  const std::size_t ve = test::record_offset(t, 1);
  const std::size_t norm = ve + 16 + 8 * 3;
  const std::size_t first_row_padding = norm + 2 * 24 + 2 * 16 + 5 * 2;
  for (std::size_t at : {norm + 20, norm + 23, first_row_padding, first_row_padding + 5}) {
    Bytes bad = good;
    bad[at] = 0x01;
    test::reseal(bad);
    BlobSummary summary;
    EXPECT_EQ(validate_blob(test::as_span(bad), summary), Status::bad_padding) << at;
    expect_refused_bind_keeps_model<Fixed16>(Placed(bad, 0).bytes, Status::bad_padding);
  }
}

TEST(InPlace, AShapeMismatchInAnyNetworkBindsNothing) {
  TestBlob t = v2(test::cartpole_float_blob(12));
  t.networks[2] = t.networks[0];  // a second actor-shaped network as the fallback
  t.networks[2].role = Role::fallback;
  const Placed p(test::encode(t), 0);
  expect_refused_bind_keeps_model<float>(p.bytes, Status::shape_mismatch);
}

}  // namespace
}  // namespace imbrt
