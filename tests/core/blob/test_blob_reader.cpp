// parse_blob: round trip of every field, every validation status provoked by
// a crafted file, and refusal of every single-byte corruption.
#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstring>
#include <functional>
#include <limits>

#include "core/blob/blob_reader.hpp"
#include "core/base/crc32.hpp"
#include "tests/core/blob/test_blob_builder.hpp"

namespace imbrt {
namespace {

using test::Bytes;
using test::TestBlob;

Status parse(const Bytes& b) {
  BlobView view;
  return parse_blob(test::as_span(b), view);
}

void put16(Bytes& b, std::size_t at, unsigned v) { b[at] = v & 0xFF, b[at + 1] = (v >> 8) & 0xFF; }
void put32(Bytes& b, std::size_t at, std::uint32_t v) {
  for (int k = 0; k < 4; ++k) b[at + k] = static_cast<std::uint8_t>(v >> (8 * k));
}

TEST(Crc32, MatchesTheIeeeCheckValue) {
  const char* text = "123456789";
  EXPECT_EQ(crc32(std::as_bytes(std::span<const char>(text, 9))), 0xCBF43926u);
  const auto whole = std::as_bytes(std::span<const char>(text, 9));
  EXPECT_EQ(crc32_update(crc32(whole.first(4)), whole.subspan(4)), 0xCBF43926u);
}

TEST(BlobRoundTrip, FloatViewDecodesEveryField) {
  const TestBlob blob = test::cartpole_float_blob(1);
  const Bytes bytes = test::encode(blob);
  BlobView v;
  ASSERT_EQ(parse_blob(test::as_span(bytes), v), Status::ok);
  EXPECT_EQ(v.number_type, NumberType::float32);
  EXPECT_EQ(std::string(v.metadata.plant_id.data()), "cartpole");
  EXPECT_EQ(v.metadata.control_period_us, 20000u);
  EXPECT_EQ(v.metadata.bridge_horizon_steps, 5);
  EXPECT_EQ(v.metadata.action_scale, 10.0f);
  EXPECT_EQ(std::string(v.metadata.provenance.data()), blob.provenance);
  ASSERT_EQ(v.network_count, 3);
  for (int n = 0; n < 3; ++n) {
    const auto& want = blob.networks[n];
    const auto& got = v.networks[n];
    EXPECT_EQ(got.role, want.role);
    EXPECT_EQ(got.residual, want.residual);
    EXPECT_EQ(got.input_dim, want.input_dim());
    EXPECT_EQ(got.output_dim, want.output_dim());
    ASSERT_EQ(got.layer_count, static_cast<int>(want.layers.size()));
    for (int i = 0; i < got.input_dim; ++i) {
      EXPECT_EQ(std::bit_cast<std::uint32_t>(le::f32_at(got.input_offset, i)), std::bit_cast<std::uint32_t>(want.input_offset[i]));
      EXPECT_EQ(std::bit_cast<std::uint32_t>(le::f32_at(got.input_scale, i)), std::bit_cast<std::uint32_t>(want.input_scale[i]));
    }
    for (int j = 0; j < got.output_dim; ++j) {
      EXPECT_EQ(le::f32_at(got.output_scale, j), want.output_scale[j]);
      EXPECT_EQ(le::f32_at(got.output_offset, j), want.output_offset[j]);
    }
    for (int k = 0; k < got.layer_count; ++k) {
      const auto& wl = want.layers[k];
      const auto& gl = got.layers[k];
      EXPECT_EQ(gl.in, wl.in);
      EXPECT_EQ(gl.out, wl.out);
      EXPECT_EQ(gl.activation, wl.activation);
      ASSERT_EQ(gl.weight.size(), 4 * wl.weight.size());
      for (std::size_t i = 0; i < wl.weight.size(); ++i)
        ASSERT_EQ(std::bit_cast<std::uint32_t>(le::f32_at(gl.weight, i)), std::bit_cast<std::uint32_t>(wl.weight[i]));
      for (std::size_t i = 0; i < wl.bias.size(); ++i) ASSERT_EQ(le::f32_at(gl.bias, i), wl.bias[i]);
    }
  }
}

TEST(BlobRoundTrip, FixedViewDecodesQFormatsAndIntegers) {
  const TestBlob blob = test::cartpole_fixed_blob(2);
  const Bytes bytes = test::encode(blob);
  BlobView v;
  ASSERT_EQ(parse_blob(test::as_span(bytes), v), Status::ok);
  EXPECT_EQ(v.number_type, NumberType::fixed16);
  for (int n = 0; n < v.network_count; ++n) {
    const auto& want = blob.networks[n];
    const auto& got = v.networks[n];
    EXPECT_EQ(got.input_frac_bits, want.input_frac_bits);
    for (int k = 0; k < got.layer_count; ++k) {
      const auto& wl = want.layers[k];
      const auto& gl = got.layers[k];
      EXPECT_EQ(gl.weight_frac_bits, wl.weight_frac_bits);
      EXPECT_EQ(gl.output_frac_bits, wl.output_frac_bits);
      for (std::size_t i = 0; i < wl.weight_q.size(); ++i) ASSERT_EQ(le::i16_at(gl.weight, i), wl.weight_q[i]);
      for (std::size_t i = 0; i < wl.bias_q.size(); ++i) ASSERT_EQ(le::i32_at(gl.bias, i), wl.bias_q[i]);
    }
  }
}

TEST(BlobRoundTrip, FullTextFieldsNeedNoTerminator) {
  TestBlob blob = test::cartpole_float_blob(3);
  blob.plant_id = "0123456789abcdef";  // exactly 16 bytes
  blob.provenance = std::string(96, 'p');
  BlobView v;
  const Bytes bytes = test::encode(blob);
  ASSERT_EQ(parse_blob(test::as_span(bytes), v), Status::ok);
  EXPECT_EQ(std::string(v.metadata.plant_id.data(), 16), blob.plant_id);
  EXPECT_EQ(std::string(v.metadata.provenance.data(), 96), blob.provenance);
}

// ---- every validation status from a crafted file -------------------------

struct Craft {
  const char* what;
  std::function<void(TestBlob&)> edit_blob;  // applied before encoding
  std::function<void(Bytes&)> edit_bytes;    // applied after encoding
  bool reseal;                               // recompute the CRC after edit_bytes
  Status expected;
};

constexpr std::size_t kRec0 = 160;  // first network record (the actor)

void check_crafts(const TestBlob& base, const std::vector<Craft>& crafts) {
  for (const auto& c : crafts) {
    TestBlob blob = base;
    if (c.edit_blob) c.edit_blob(blob);
    Bytes bytes = test::encode(blob);
    if (c.edit_bytes) c.edit_bytes(bytes);
    if (c.reseal) test::reseal(bytes);
    EXPECT_EQ(parse(bytes), c.expected) << c.what << ": got " << to_string(parse(bytes));
  }
}

TEST(BlobValidation, FramingFailures) {
  check_crafts(test::cartpole_float_blob(4), {
      {"shorter than header+metadata+crc", {}, [](Bytes& b) { b.resize(163); }, false, Status::truncated},
      {"empty", {}, [](Bytes& b) { b.clear(); }, false, Status::truncated},
      {"bad magic", {}, [](Bytes& b) { b[0] = 'X'; }, false, Status::bad_magic},
      {"bad magic last byte", {}, [](Bytes& b) { b[3] = 'r'; }, false, Status::bad_magic},
      {"version 3", {}, [](Bytes& b) { put16(b, 4, 3); }, false, Status::unsupported_version},
      {"version 0", {}, [](Bytes& b) { put16(b, 4, 0); }, false, Status::unsupported_version},
      {"total_size beyond buffer", {}, [](Bytes& b) { put32(b, 8, static_cast<std::uint32_t>(b.size() + 1)); }, false,
       Status::truncated},
      {"buffer cut short", {}, [](Bytes& b) { b.pop_back(); }, false, Status::truncated},
      {"buffer longer than total_size", {}, [](Bytes& b) { b.push_back(0); }, false, Status::size_mismatch},
      {"payload byte flipped", {}, [](Bytes& b) { b[b.size() / 2] ^= 0x10; }, false, Status::crc_mismatch},
      {"crc byte flipped", {}, [](Bytes& b) { b.back() ^= 0x80; }, false, Status::crc_mismatch},
  });
}

TEST(BlobValidation, HeaderAndReservedFields) {
  check_crafts(test::cartpole_float_blob(5), {
      {"header_size", {}, [](Bytes& b) { put16(b, 6, 33); }, true, Status::bad_header},
      {"number_type 2", {}, [](Bytes& b) { b[12] = 2; }, true, Status::bad_header},
      {"network_count 0", {}, [](Bytes& b) { b[13] = 0; }, true, Status::bad_header},
      {"network_count 9", {}, [](Bytes& b) { b[13] = 9; }, true, Status::bad_header},
      {"header reserved u16", {}, [](Bytes& b) { b[15] = 1; }, true, Status::bad_header},
      {"metadata_size", {}, [](Bytes& b) { put32(b, 16, 127); }, true, Status::bad_header},
      {"header reserved u32 #0", {}, [](Bytes& b) { b[20] = 1; }, true, Status::bad_header},
      {"header reserved u32 #1", {}, [](Bytes& b) { b[25] = 1; }, true, Status::bad_header},
      {"header reserved u32 #2", {}, [](Bytes& b) { b[31] = 1; }, true, Status::bad_header},
      {"ve_bound_dim without its block", {}, [](Bytes& b) { b[32 + 23] = 1; }, true, Status::bad_header},
      {"metadata reserved u32", {}, [](Bytes& b) { b[32 + 28] = 1; }, true, Status::bad_header},
      {"network flags reserved bit", {}, [](Bytes& b) { b[kRec0 + 2] |= 2; }, true, Status::bad_header},
      {"network reserved u32", {}, [](Bytes& b) { b[kRec0 + 14] = 1; }, true, Status::bad_header},
      {"layer reserved byte", {}, [](Bytes& b) { b[kRec0 + 16 + 8 + 7] = 1; }, true, Status::bad_header},
  });
}

TEST(BlobValidation, NetworkRecordFailures) {
  check_crafts(test::cartpole_float_blob(6), {
      {"role 0", {}, [](Bytes& b) { b[kRec0] = 0; }, true, Status::bad_role},
      {"role 5", {}, [](Bytes& b) { b[kRec0] = 5; }, true, Status::bad_role},
      {"role 255", {}, [](Bytes& b) { b[kRec0] = 255; }, true, Status::bad_role},
      {"duplicate role", [](TestBlob& t) { t.networks[2].role = Role::actor; }, {}, false, Status::duplicate_role},
      {"layer_count 0", {}, [](Bytes& b) { b[kRec0 + 1] = 0; }, true, Status::shape_mismatch},
      {"layer_count 9", {}, [](Bytes& b) { b[kRec0 + 1] = 9; }, true, Status::shape_mismatch},
      {"input_dim 0", {}, [](Bytes& b) { put16(b, kRec0 + 4, 0); }, true, Status::shape_mismatch},
      {"input_dim 257", {}, [](Bytes& b) { put16(b, kRec0 + 4, 257); }, true, Status::shape_mismatch},
      {"input_dim != layer 0 in", {}, [](Bytes& b) { put16(b, kRec0 + 4, 5); }, true, Status::shape_mismatch},
      {"output_dim != last out", {}, [](Bytes& b) { put16(b, kRec0 + 6, 2); }, true, Status::shape_mismatch},
      {"layer chain broken", {}, [](Bytes& b) { put16(b, kRec0 + 16 + 8, 63); }, true, Status::shape_mismatch},
      {"layer out 0", {}, [](Bytes& b) { put16(b, kRec0 + 16 + 2, 0); }, true, Status::shape_mismatch},
      {"residual with output_dim > input_dim",
       [](TestBlob& t) {
         std::mt19937_64 rng(1);
         t.networks[2] = test::random_network(Role::critic, 2, {{3, Activation::identity}}, true, rng);
       },
       {}, false, Status::shape_mismatch},
      {"activation 3", {}, [](Bytes& b) { b[kRec0 + 16 + 4] = 3; }, true, Status::bad_activation},
      {"float blob with weight_frac_bits", [](TestBlob& t) { t.networks[0].layers[1].weight_frac_bits = 3; }, {}, false,
       Status::bad_q_format},
      {"float blob with input_frac_bits", [](TestBlob& t) { t.networks[1].input_frac_bits = 1; }, {}, false,
       Status::bad_q_format},
      {"record_size too big", {}, [](Bytes& b) { b[kRec0 + 8] += 4; }, true, Status::truncated},
      {"record_size too small", {}, [](Bytes& b) { b[kRec0 + 8] -= 4; }, true, Status::truncated},
      {"more networks than records", {}, [](Bytes& b) { b[13] = 4; }, true, Status::truncated},
      {"records run past the crc",
       {},
       [](Bytes& b) {
         b.resize(kRec0 + 16 + 8 * 3 + 64 + 4);
         put32(b, 8, static_cast<std::uint32_t>(b.size()));
       },
       true, Status::truncated},
      {"leftover bytes before the crc", {}, [](Bytes& b) { b[13] = 2; }, true, Status::size_mismatch},
  });
}

TEST(BlobValidation, NonFiniteValues) {
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const float inf = std::numeric_limits<float>::infinity();
  check_crafts(test::cartpole_float_blob(7), {
      {"NaN weight", [=](TestBlob& t) { t.networks[0].layers[1].weight[77] = nan; }, {}, false, Status::non_finite},
      {"inf bias", [=](TestBlob& t) { t.networks[1].layers[2].bias[3] = -inf; }, {}, false, Status::non_finite},
      {"NaN input offset", [=](TestBlob& t) { t.networks[2].input_offset[1] = nan; }, {}, false, Status::non_finite},
      {"zero input scale", [](TestBlob& t) { t.networks[0].input_scale[3] = 0.0f; }, {}, false, Status::non_finite},
      {"zero output scale", [](TestBlob& t) { t.networks[1].output_scale[0] = -0.0f; }, {}, false, Status::non_finite},
      {"inf output offset", [=](TestBlob& t) { t.networks[1].output_offset[2] = inf; }, {}, false, Status::non_finite},
      {"NaN action_scale", [=](TestBlob& t) { t.action_scale = nan; }, {}, false, Status::non_finite},
  });
}

TEST(BlobValidation, FixedPointFormats) {
  const float nan = std::numeric_limits<float>::quiet_NaN();
  check_crafts(test::cartpole_fixed_blob(8), {
      {"output_frac_bits 16", [](TestBlob& t) { t.networks[0].layers[0].output_frac_bits = 16; }, {}, false,
       Status::bad_q_format},
      {"weight_frac_bits -1", [](TestBlob& t) { t.networks[1].layers[2].weight_frac_bits = -1; }, {}, false,
       Status::bad_q_format},
      {"input_frac_bits 20", [](TestBlob& t) { t.networks[2].input_frac_bits = 20; }, {}, false, Status::bad_q_format},
      {"accumulator headroom",
       [](TestBlob& t) {
         for (auto& w : t.networks[0].layers[1].weight_q) w = 1100;  // 64 · 1100 · 32767 > 2^31
       },
       {}, false, Status::bad_q_format},
      {"headroom from the bias alone", [](TestBlob& t) { t.networks[2].layers[0].bias_q[0] = std::numeric_limits<std::int32_t>::min(); },
       {}, false, Status::bad_q_format},
      {"NaN normalisation in a fixed blob", [=](TestBlob& t) { t.networks[0].input_scale[0] = nan; }, {}, false,
       Status::non_finite},
  });
}

TEST(BlobValidation, HeadroomRuleIsExactAtTheLimit) {
  TestBlob t = test::cartpole_fixed_blob(9);
  auto& fb = t.networks[2].layers[0];  // one row of 4 weights
  fb.weight_q = {32767, -32767, 0, 0};  // the bias brings the row exactly to the limit
  const std::int64_t used = 2LL * 32767 * 32767;
  fb.bias_q = {static_cast<std::int32_t>((1LL << 31) - 1 - used)};
  EXPECT_EQ(parse(test::encode(t)), Status::ok);
  fb.bias_q = {static_cast<std::int32_t>((1LL << 31) - used)};
  EXPECT_EQ(parse(test::encode(t)), Status::bad_q_format);
}

// ---- corruption ----------------------------------------------------------

// A float or fixed blob holding only the 4 -> 1 fallback (248 bytes).
TestBlob fallback_only_blob(NumberType type) {
  TestBlob t = type == NumberType::float32 ? test::cartpole_float_blob(10) : test::cartpole_fixed_blob(10);
  t.networks = {t.networks[2]};
  return t;
}

// Three small networks (actor, residual VE, fallback) in one blob.
TestBlob small_multi_network_blob(NumberType type) {
  std::mt19937_64 rng(13);
  TestBlob t;
  t.networks.push_back(test::random_network(
      Role::actor, 4, {{8, Activation::relu}, {6, Activation::relu}, {1, Activation::tanh}}, false, rng));
  t.networks.push_back(test::random_network(Role::ve, 5, {{7, Activation::tanh}, {4, Activation::identity}}, true, rng));
  t.networks.push_back(test::random_network(Role::fallback, 4, {{1, Activation::identity}}, false, rng));
  if (type == NumberType::fixed16) {
    t.number_type = type;
    for (auto& n : t.networks) {
      std::vector<std::vector<float>> calibration;
      for (int k = 0; k < 200; ++k) calibration.push_back(test::random_physical_input(n, rng));
      n = test::quantize(n, calibration);
    }
  }
  return t;
}

TEST(BlobCorruption, EverySingleByteValueChangeOfASmallBlobIsRefused) {
  for (NumberType type : {NumberType::float32, NumberType::fixed16}) {
    const Bytes good = test::encode(fallback_only_blob(type));
    ASSERT_EQ(parse(good), Status::ok);
    Bytes bad = good;
    for (std::size_t i = 0; i < good.size(); ++i) {
      for (int delta = 1; delta < 256; ++delta) {
        bad[i] = static_cast<std::uint8_t>(good[i] ^ delta);
        ASSERT_NE(parse(bad), Status::ok) << "byte " << i << " xor " << delta;
      }
      bad[i] = good[i];
    }
  }
}

TEST(BlobCorruption, EveryByteOfAMultiNetworkBlobIsProtected) {
  for (NumberType type : {NumberType::float32, NumberType::fixed16}) {
    const Bytes good = test::encode(small_multi_network_blob(type));
    ASSERT_EQ(parse(good), Status::ok);
    Bytes bad = good;
    for (std::size_t i = 0; i < good.size(); ++i) {
      for (int delta : {0x01, 0x80, 0xFF, static_cast<int>(1 + i % 255)}) {
        bad[i] = static_cast<std::uint8_t>(good[i] ^ delta);
        ASSERT_NE(parse(bad), Status::ok) << "byte " << i << " xor " << delta;
      }
      bad[i] = good[i];
    }
  }
}

TEST(BlobCorruption, EveryTruncationIsRefused) {
  const Bytes good = test::encode(test::cartpole_fixed_blob(12));
  for (std::size_t n = 0; n < good.size(); ++n)
    ASSERT_EQ(parse_blob(test::as_span(good).first(n), *std::make_unique<BlobView>()), Status::truncated) << n;
}

}  // namespace
}  // namespace imbrt
