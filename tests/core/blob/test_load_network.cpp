// load_network / load_networks: compiled-shape checks, every load status,
// bit-exact round trip, and all-or-nothing behaviour of refused loads.
#include <gtest/gtest.h>

#include <cstring>
#include <random>

#include "core/blob/blob_reader.hpp"
#include "core/blob/load_network.hpp"
#include "core/plants/cartpole/profile.hpp"
#include "targets/mps2/selftest_corruption.hpp"
#include "tests/core/blob/test_blob_builder.hpp"

namespace imbrt {
namespace {

using test::Bytes;
using test::TestBlob;

struct Parsed {
  Bytes bytes;  // the view points into these
  BlobView view;
  Status status;
  explicit Parsed(const TestBlob& t) : bytes(test::encode(t)), view{}, status(parse_blob(test::as_span(bytes), view)) {}
};

template <class S>
TestBlob cartpole_blob(std::uint64_t seed) {
  return std::is_same_v<S, float> ? test::cartpole_float_blob(seed) : test::cartpole_fixed_blob(seed);
}

TEST(LoadNetwork, LoadsEveryCartpoleRoleForBothNumberTypes) {
  Parsed f(test::cartpole_float_blob(1)), q(test::cartpole_fixed_blob(1));
  ASSERT_EQ(f.status, Status::ok);
  ASSERT_EQ(q.status, Status::ok);
  static CartpoleActor<float> a;
  static CartpoleVe<float> v;
  static CartpoleFallback<float> b;
  EXPECT_EQ(load_networks(f.view, LoadTarget{Role::actor, a}, LoadTarget{Role::ve, v}, LoadTarget{Role::fallback, b}),
            Status::ok);
  static CartpoleActor<Fixed16> aq;
  static CartpoleVe<Fixed16> vq;
  static CartpoleFallback<Fixed16> bq;
  EXPECT_EQ(load_networks(q.view, LoadTarget{Role::actor, aq}, LoadTarget{Role::ve, vq}, LoadTarget{Role::fallback, bq}),
            Status::ok);
}

TEST(LoadNetwork, EveryLoadStatusFromACraftedBlob) {
  Parsed f(test::cartpole_float_blob(2)), q(test::cartpole_fixed_blob(2));
  static CartpoleActor<float> actor;
  static CartpoleVe<float> ve;
  static CartpoleActor<Fixed16> actor_q;
  TestBlob no_ve = test::cartpole_float_blob(2);
  no_ve.networks.erase(no_ve.networks.begin() + 1);
  Parsed missing(no_ve);
  EXPECT_EQ(load_network(missing.view, Role::ve, ve), Status::missing_network);
  EXPECT_EQ(load_network(f.view, Role::critic, actor), Status::missing_network);
  EXPECT_EQ(load_network(q.view, Role::actor, actor), Status::number_type_mismatch);
  EXPECT_EQ(load_network(f.view, Role::actor, actor_q), Status::number_type_mismatch);
  // Compiled shape differs from the blob's.
  static MlpT<float, DenseT<float, 4, 32, Activation::relu>, DenseT<float, 32, 64, Activation::relu>,
              DenseT<float, 64, 1, Activation::tanh>>
      narrow;
  EXPECT_EQ(load_network(f.view, Role::actor, narrow), Status::shape_mismatch);
  static MlpT<float, DenseT<float, 4, 64, Activation::relu>, DenseT<float, 64, 64, Activation::relu>,
              DenseT<float, 64, 1, Activation::identity>>
      wrong_activation;
  EXPECT_EQ(load_network(f.view, Role::actor, wrong_activation), Status::shape_mismatch);
  static MlpT<float, DenseT<float, 4, 64, Activation::relu>, DenseT<float, 64, 1, Activation::tanh>> two_layers;
  EXPECT_EQ(load_network(f.view, Role::actor, two_layers), Status::shape_mismatch);
  static MlpT<float, DenseT<float, 5, 64, Activation::relu>, DenseT<float, 64, 64, Activation::relu>,
              DenseT<float, 64, 4, Activation::identity>>
      ve_without_residual;
  EXPECT_EQ(load_network(f.view, Role::ve, ve_without_residual), Status::shape_mismatch);
  CartpoleFallback<float> fallback;
  EXPECT_EQ(load_network(f.view, Role::actor, fallback), Status::shape_mismatch);
}

TEST(LoadNetwork, FixedNormalisationMustFitQ16_16) {
  CartpoleFallback<Fixed16> fb;
  TestBlob t = test::cartpole_fixed_blob(3);
  t.networks[2].input_offset[0] = 40000.0f;  // finite, but outside Q16.16
  Parsed far_offset(t);
  ASSERT_EQ(far_offset.status, Status::ok);
  EXPECT_EQ(load_network(far_offset.view, Role::fallback, fb), Status::bad_q_format);
  t = test::cartpole_fixed_blob(3);
  t.networks[2].output_scale[0] = 1e12f;  // no int32 result could hold it
  Parsed huge_scale(t);
  ASSERT_EQ(huge_scale.status, Status::ok);
  EXPECT_EQ(load_network(huge_scale.view, Role::fallback, fb), Status::bad_q_format);
  t = test::cartpole_fixed_blob(3);
  t.networks[2].input_scale[1] = 1e-38f;  // found by the fuzzer: would round to a zero multiplier
  Parsed tiny_scale(t);
  ASSERT_EQ(tiny_scale.status, Status::ok);
  EXPECT_EQ(load_network(tiny_scale.view, Role::fallback, fb), Status::bad_q_format);
  t = test::cartpole_fixed_blob(3);
  t.networks[2].input_scale[1] = 1e-12f;  // small but representable
  Parsed small_scale(t);
  EXPECT_EQ(load_network(small_scale.view, Role::fallback, fb), Status::ok);
}

// Loading a blob gives exactly (bit for bit) the network that was written:
// compared with a model whose weights are assigned directly from the source.
TEST(LoadNetwork, FloatRoundTripIsBitExact) {
  const TestBlob t = test::cartpole_float_blob(4);
  Parsed p(t);
  static CartpoleVe<float> loaded, direct;
  ASSERT_EQ(load_network(p.view, Role::ve, loaded), Status::ok);
  const auto& src = t.networks[1];
  auto assign = [&](auto& layer, const test::TestLayer& l) {
    for (int o = 0; o < l.out; ++o) {
      for (int i = 0; i < l.in; ++i) layer.weight(o, i) = l.weight[o * l.in + i];
      layer.bias[o] = l.bias[o];
    }
  };
  assign(std::get<0>(direct.layers), src.layers[0]);
  assign(std::get<1>(direct.layers), src.layers[1]);
  assign(std::get<2>(direct.layers), src.layers[2]);
  std::copy(src.input_offset.begin(), src.input_offset.end(), direct.norm.input_offset.begin());
  std::copy(src.input_scale.begin(), src.input_scale.end(), direct.norm.input_scale.begin());
  std::copy(src.output_scale.begin(), src.output_scale.end(), direct.norm.output_scale.begin());
  std::copy(src.output_offset.begin(), src.output_offset.end(), direct.norm.output_offset.begin());
  std::mt19937_64 rng(5);
  for (int n = 0; n < 1000; ++n) {
    const auto x = test::random_physical_input(src, rng);
    std::array<float, 5> in{};
    std::copy(x.begin(), x.end(), in.begin());
    std::array<float, 4> a{}, b{};
    loaded.forward(in, a);
    direct.forward(in, b);
    ASSERT_EQ(std::memcmp(a.data(), b.data(), sizeof a), 0) << n;
  }
}

TEST(LoadNetwork, FixedRoundTripIsBitExactAndDeterministic) {
  const TestBlob t = test::cartpole_fixed_blob(6);
  Parsed p1(t), p2(t);
  ASSERT_EQ(p1.bytes, p2.bytes);
  static CartpoleActor<Fixed16> a1, a2;
  ASSERT_EQ(load_network(p1.view, Role::actor, a1), Status::ok);
  ASSERT_EQ(load_network(p2.view, Role::actor, a2), Status::ok);
  const auto& l = t.networks[0].layers[1];
  const auto& k = std::get<1>(a1.layers);
  for (int o = 0; o < l.out; ++o)
    for (int i = 0; i < l.in; ++i) ASSERT_EQ(k.weight_at(o, i), l.weight_q[o * l.in + i]);
  const auto& first = std::get<0>(a1.layers);  // 4 inputs: no padding; check the VE's 5 below
  EXPECT_EQ(first.weight_at(63, 3), t.networks[0].layers[0].weight_q[63 * 4 + 3]);
  static CartpoleVe<Fixed16> ve;
  ASSERT_EQ(load_network(p1.view, Role::ve, ve), Status::ok);
  const auto& ve_first = std::get<0>(ve.layers);
  for (int o = 0; o < 64; ++o) {
    for (int i = 0; i < 5; ++i) ASSERT_EQ(ve_first.weight_at(o, i), t.networks[1].layers[0].weight_q[o * 5 + i]);
    for (int i = 5; i < ve_first.kStride; ++i) ASSERT_EQ(ve_first.weight_at(o, i), 0) << "padding must stay zero";
  }
  for (std::size_t i = 0; i < l.bias_q.size(); ++i) ASSERT_EQ(k.bias[i], l.bias_q[i]);
  std::mt19937_64 rng(7);
  for (int n = 0; n < 1000; ++n) {
    std::array<std::int32_t, 4> in{};
    for (auto& v : in) v = static_cast<std::int32_t>(rng() % 400000) - 200000;
    std::array<std::int32_t, 1> y1{}, y2{};
    a1.forward_q16(in, y1);
    a2.forward_q16(in, y2);
    ASSERT_EQ(y1[0], y2[0]);
  }
}

// ---- a refused load leaves the previous model in place --------------------

// How a test loads a blob: through a BlobView of every network (host tools),
// or validate_blob + one network view at a time (load_cartpole_networks, firmware).
enum class LoadPath { blob_view, summary };

template <class S>
struct Models {
  CartpoleActor<S> actor;
  CartpoleVe<S> ve;
  CartpoleFallback<S> fallback;
  LoadPath path = LoadPath::blob_view;
  Status load(std::span<const std::byte> bytes) {
    if (path == LoadPath::summary) {
      BlobSummary summary;
      if (Status s = validate_blob(bytes, summary); s != Status::ok) return s;
      return load_networks(bytes, summary, LoadTarget{Role::actor, actor}, LoadTarget{Role::ve, ve},
                           LoadTarget{Role::fallback, fallback});
    }
    BlobView v;
    if (Status s = parse_blob(bytes, v); s != Status::ok) return s;
    return load_networks(v, LoadTarget{Role::actor, actor}, LoadTarget{Role::ve, ve},
                         LoadTarget{Role::fallback, fallback});
  }
  // Outputs of all three networks on fixed inputs, as raw bytes.
  std::vector<float> outputs() const {
    std::vector<float> all;
    std::mt19937_64 rng(99);
    std::uniform_real_distribution<float> u(-1.0f, 1.0f);
    for (int n = 0; n < 50; ++n) {
      std::array<float, 4> s{u(rng), u(rng), u(rng), u(rng)};
      std::array<float, 5> sa{s[0], s[1], s[2], s[3], u(rng)};
      std::array<float, 1> a{}, f{};
      std::array<float, 4> d{};
      actor.forward(s, a), ve.forward(sa, d), fallback.forward(s, f);
      all.insert(all.end(), {a[0], f[0], d[0], d[1], d[2], d[3]});
    }
    return all;
  }
};

template <class S>
void refused_loads_change_nothing(LoadPath path) {
  static Models<S> m;
  m.path = path;
  Parsed first(cartpole_blob<S>(20));
  ASSERT_EQ(m.load(test::as_span(first.bytes)), Status::ok);
  const std::vector<float> before = m.outputs();

  // The actor and VE of this blob are fine and different; only the fallback is wrong.
  TestBlob wrong_fallback = cartpole_blob<S>(21);
  std::mt19937_64 rng(3);
  auto fb = test::random_network(Role::fallback, 4, {{2, Activation::identity}, {1, Activation::identity}}, false, rng);
  if constexpr (!std::is_same_v<S, float>) fb = test::quantize(fb, {{0.1f, 0.2f, 0.3f, 0.4f}});
  wrong_fallback.networks[2] = fb;
  Parsed p1(wrong_fallback);
  ASSERT_EQ(p1.status, Status::ok);
  EXPECT_EQ(m.load(test::as_span(p1.bytes)), Status::shape_mismatch);

  TestBlob no_fallback = cartpole_blob<S>(22);
  no_fallback.networks.pop_back();
  Parsed p2(no_fallback);
  EXPECT_EQ(m.load(test::as_span(p2.bytes)), Status::missing_network);

  Parsed other_type(cartpole_blob<std::conditional_t<std::is_same_v<S, float>, Fixed16, float>>(23));
  EXPECT_EQ(m.load(test::as_span(other_type.bytes)), Status::number_type_mismatch);
  EXPECT_EQ(load_network(other_type.view, Role::actor, m.actor), Status::number_type_mismatch);

  // A corrupted byte behind a recomputed CRC: the reader accepts it (a valid
  // activation code), so the load stage must be what refuses it. It is the
  // last network's, so a loader that stored actor and VE before checking the
  // fallback would change the models.
  const TestBlob good_blob = cartpole_blob<S>(24);
  Parsed good(good_blob);
  Bytes corrupted = good.bytes;
  const std::size_t fallback_activation = test::record_offset(good_blob, 2) + blob::kNetworkHeaderSize + 4;
  ASSERT_EQ(corrupted[fallback_activation], static_cast<std::uint8_t>(Activation::identity));
  corrupted[fallback_activation] = static_cast<std::uint8_t>(Activation::relu);
  test::reseal(corrupted);
  BlobView scratch;
  ASSERT_EQ(parse_blob(test::as_span(corrupted), scratch), Status::ok) << "the reader must not be what refuses it";
  EXPECT_EQ(m.load(test::as_span(corrupted)), Status::shape_mismatch);

  EXPECT_EQ(m.outputs(), before) << "a refused load changed a model";
  ASSERT_EQ(m.load(test::as_span(good.bytes)), Status::ok);
  EXPECT_NE(m.outputs(), before) << "a successful load must replace the models";
}

TEST(LoadAllOrNothing, RefusedFloatLoadsLeaveTheOldModelsInPlace) {
  refused_loads_change_nothing<float>(LoadPath::blob_view);
}
TEST(LoadAllOrNothing, RefusedFixedLoadsLeaveTheOldModelsInPlace) {
  refused_loads_change_nothing<Fixed16>(LoadPath::blob_view);
}
TEST(LoadAllOrNothing, RefusedFloatLoadsThroughTheSummaryLeaveTheOldModelsInPlace) {
  refused_loads_change_nothing<float>(LoadPath::summary);
}
TEST(LoadAllOrNothing, RefusedFixedLoadsThroughTheSummaryLeaveTheOldModelsInPlace) {
  refused_loads_change_nothing<Fixed16>(LoadPath::summary);
}

// find_network on a validated blob yields the same view parse_blob does, for every role.
TEST(FindNetwork, EqualsTheBlobViewsNetworks) {
  for (const TestBlob& t : {test::cartpole_float_blob(30), test::cartpole_fixed_blob(31)}) {
    Parsed p(t);
    ASSERT_EQ(p.status, Status::ok);
    BlobSummary summary;
    ASSERT_EQ(validate_blob(test::as_span(p.bytes), summary), Status::ok);
    EXPECT_EQ(summary.network_count, p.view.network_count);
    for (Role role : {Role::actor, Role::ve, Role::fallback, Role::critic}) {
      NetworkView n;
      const NetworkView* want = p.view.find(role);
      ASSERT_EQ(find_network(test::as_span(p.bytes), summary, role, n), want ? Status::ok : Status::missing_network);
      if (want == nullptr) continue;
      EXPECT_EQ(n.input_dim, want->input_dim);
      EXPECT_EQ(n.layer_count, want->layer_count);
      EXPECT_EQ(n.input_scale.data(), want->input_scale.data());
      for (int k = 0; k < n.layer_count; ++k) {
        EXPECT_EQ(n.layers[k].weight.data(), want->layers[k].weight.data());
        EXPECT_EQ(n.layers[k].weight.size(), want->layers[k].weight.size());
        EXPECT_EQ(n.layers[k].bias.data(), want->layers[k].bias.data());
      }
    }
  }
}

// The host twin of the firmware self-test's second corruption
// (targets/mps2/fw_core_selftest.cpp): the same helper, the same expectations.
template <class S>
void selftest_corruption_is_refused_by_the_load_stage() {
  Parsed good(cartpole_blob<S>(25));
  static CartpoleActor<S> actor;
  ASSERT_EQ(load_network(good.view, Role::actor, actor), Status::ok);
  std::array<float, 1> before{}, after{};
  actor.forward({0.1f, -0.2f, 0.03f, 0.4f}, before);
  Bytes copy = good.bytes;
  const std::span<std::byte> bytes(reinterpret_cast<std::byte*>(copy.data()), copy.size());
  ASSERT_TRUE(mps2::corrupt_actor_activation_behind_valid_crc(bytes));
  EXPECT_NE(copy, good.bytes);
  BlobView resealed;
  ASSERT_EQ(parse_blob(bytes, resealed), Status::ok) << "the reader must not be what refuses it";
  EXPECT_EQ(load_network(resealed, Role::actor, actor), Status::shape_mismatch);
  actor.forward({0.1f, -0.2f, 0.03f, 0.4f}, after);
  EXPECT_EQ(before, after) << "a refused load changed the actor";
}

TEST(SelftestCorruption, FloatIsRefusedByTheLoadStage) { selftest_corruption_is_refused_by_the_load_stage<float>(); }
TEST(SelftestCorruption, FixedIsRefusedByTheLoadStage) { selftest_corruption_is_refused_by_the_load_stage<Fixed16>(); }

}  // namespace
}  // namespace imbrt
