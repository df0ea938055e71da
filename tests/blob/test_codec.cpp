// encode_blob → core parse_blob round trips, decode_blob, framing and errors.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <stdexcept>
#include <string_view>

#include "blob_test_util.hpp"
#include "core/blob/blob_reader.hpp"
#include "core/base/byte_io.hpp"
#include "tools/blob/blob_codec.hpp"
#include "core/base/crc32.hpp"
#include "tools/blob/example_blob.hpp"

namespace {

using imb::HostBlob;
using imbrt::NumberType;

imbrt::Status parse(const std::vector<std::uint8_t>& bytes, imbrt::BlobView& view) {
  return imbrt::parse_blob(std::as_bytes(std::span(bytes)), view);
}

std::string text(const std::array<char, 16>& a) { return std::string(a.data(), strnlen(a.data(), a.size())); }
std::string text(const std::array<char, 96>& a) { return std::string(a.data(), strnlen(a.data(), a.size())); }

void expect_floats(std::span<const std::byte> got, const std::vector<float>& want) {
  ASSERT_EQ(got.size(), want.size() * 4);
  for (std::size_t i = 0; i < want.size(); ++i) EXPECT_EQ(imbrt::le::f32_at(got, i), want[i]) << "index " << i;
}

void expect_view_matches(const imbrt::BlobView& v, const HostBlob& b) {
  const bool fixed = b.number_type == NumberType::fixed16;
  EXPECT_EQ(v.number_type, fixed ? imbrt::NumberType::fixed16 : imbrt::NumberType::float32);
  EXPECT_EQ(text(v.metadata.plant_id), b.plant_id);
  EXPECT_EQ(text(v.metadata.provenance), b.provenance);
  EXPECT_EQ(v.metadata.control_period_us, b.control_period_us);
  EXPECT_EQ(v.metadata.bridge_horizon_steps, b.bridge_horizon_steps);
  EXPECT_EQ(v.metadata.action_scale, b.action_scale);
  ASSERT_EQ(v.network_count, static_cast<int>(b.networks.size()));
  for (std::size_t n = 0; n < b.networks.size(); ++n) {
    const auto& hn = b.networks[n];
    const auto& vn = v.networks[n];
    SCOPED_TRACE("network " + std::to_string(n));
    EXPECT_EQ(static_cast<int>(vn.role), static_cast<int>(hn.role));
    EXPECT_EQ(vn.residual, hn.residual);
    EXPECT_EQ(vn.input_frac_bits, fixed ? hn.input_frac_bits : 0);
    EXPECT_EQ(vn.input_dim, hn.input_dim());
    EXPECT_EQ(vn.output_dim, hn.output_dim());
    ASSERT_EQ(vn.layer_count, static_cast<int>(hn.layers.size()));
    expect_floats(vn.input_offset, hn.input_offset);
    expect_floats(vn.input_scale, hn.input_scale);
    expect_floats(vn.output_scale, hn.output_scale);
    expect_floats(vn.output_offset, hn.output_offset);
    for (std::size_t k = 0; k < hn.layers.size(); ++k) {
      const auto& hl = hn.layers[k];
      const auto& vl = vn.layers[k];
      SCOPED_TRACE("layer " + std::to_string(k));
      EXPECT_EQ(vl.in, hl.in);
      EXPECT_EQ(vl.out, hl.out);
      EXPECT_EQ(static_cast<int>(vl.activation), static_cast<int>(hl.activation));
      if (!fixed) {
        expect_floats(vl.weight, hl.weight);
        expect_floats(vl.bias, hl.bias);
        continue;
      }
      EXPECT_EQ(vl.weight_frac_bits, hl.weight_frac_bits);
      EXPECT_EQ(vl.output_frac_bits, hl.output_frac_bits);
      // v2 rows: `in` weights, then zeros up to row_stride (a multiple of 4).
      ASSERT_EQ(vl.row_stride, (hl.in + 3) / 4 * 4);
      ASSERT_EQ(vl.weight.size(), static_cast<std::size_t>(vl.row_stride) * hl.out * 2);
      for (int o = 0; o < hl.out; ++o)
        for (int i = 0; i < vl.row_stride; ++i)
          EXPECT_EQ(imbrt::le::i16_at(vl.weight, static_cast<std::size_t>(o) * vl.row_stride + i),
                    i < hl.in ? hl.weight_q[static_cast<std::size_t>(o) * hl.in + i] : 0);
      ASSERT_EQ(vl.bias.size(), hl.bias_q.size() * 4);
      for (std::size_t i = 0; i < hl.bias_q.size(); ++i) EXPECT_EQ(imbrt::le::i32_at(vl.bias, i), hl.bias_q[i]);
    }
  }
}

TEST(Crc32, MatchesTheIeeeCheckValue) {
  const std::string_view s = "123456789";
  EXPECT_EQ(imbrt::crc32(std::as_bytes(std::span(s.data(), s.size()))), 0xCBF43926u);
}

TEST(EncodeBlob, FloatBlobParsesInCoreWithEveryField) {
  const HostBlob b = blobtest::make_small_blob(NumberType::float32);
  const auto bytes = imb::encode_blob(b);
  imbrt::BlobView view;
  ASSERT_EQ(parse(bytes, view), imbrt::Status::ok);
  expect_view_matches(view, b);
}

TEST(EncodeBlob, FixedBlobParsesInCoreWithEveryField) {
  const HostBlob b = blobtest::make_small_blob(NumberType::fixed16);
  const auto bytes = imb::encode_blob(b);
  imbrt::BlobView view;
  ASSERT_EQ(parse(bytes, view), imbrt::Status::ok);
  expect_view_matches(view, b);
}

TEST(EncodeBlob, HeaderFramingAndSizeFormula) {
  const HostBlob b = blobtest::make_small_blob(NumberType::float32);
  const auto bytes = imb::encode_blob(b, 1);
  const auto span = std::as_bytes(std::span(bytes));
  EXPECT_EQ(std::memcmp(bytes.data(), "IMBR", 4), 0);
  EXPECT_EQ(imbrt::le::u16(span, 4), 1);
  EXPECT_EQ(imbrt::le::u32(span, 8), bytes.size());
  // Record sizes from the spec's formula: 16 + 8L + 4(2in + 2out) + Σ(in·out·4 + out·4).
  const std::size_t actor = 16 + 8 * 2 + 4 * (2 * 3 + 2 * 2) + (3 * 5 * 4 + 5 * 4) + (5 * 2 * 4 + 2 * 4);
  const std::size_t ve = 16 + 8 * 1 + 4 * (2 * 4 + 2 * 3) + (4 * 3 * 4 + 3 * 4);
  EXPECT_EQ(bytes.size(), 32 + 128 + actor + ve + 4);
  EXPECT_EQ(imbrt::le::u32(span, 160 + 8), actor);
  EXPECT_EQ(imbrt::le::u32(span, bytes.size() - 4), imbrt::crc32(std::as_bytes(std::span(bytes).first(bytes.size() - 4))));
}

// v2: every array padded to 8 bytes, int16 rows to a multiple of 4 values
// (docs/blob-format.md, "Alignment and padding (v2)"), written out by hand.
TEST(EncodeBlob, V2SizeFormulaWithPadding) {
  auto p8 = [](std::size_t n) { return (n + 7) / 8 * 8; };
  const auto f = imb::encode_blob(blobtest::make_small_blob(NumberType::float32));
  const auto q = imb::encode_blob(blobtest::make_small_blob(NumberType::fixed16));
  EXPECT_EQ(imbrt::le::u16(std::as_bytes(std::span(f)), 4), 2);
  // actor 3 -> 5 -> 2, VE 4 -> 3 (make_small_blob).
  const std::size_t actor_f = 16 + 8 * 2 + 2 * p8(12) + 2 * p8(8) + p8(3 * 5 * 4) + p8(5 * 4) + p8(5 * 2 * 4) + p8(2 * 4);
  const std::size_t ve_f = 16 + 8 * 1 + 2 * p8(16) + 2 * p8(12) + p8(4 * 3 * 4) + p8(3 * 4);
  EXPECT_EQ(f.size(), 160 + actor_f + ve_f + 4);
  // Fixed point: rows of 3 and 5 weights stored as 4 and 8.
  const std::size_t actor_q = 16 + 8 * 2 + 2 * p8(12) + 2 * p8(8) + p8(4 * 5 * 2) + p8(5 * 4) + p8(8 * 2 * 2) + p8(2 * 4);
  const std::size_t ve_q = 16 + 8 * 1 + 2 * p8(16) + 2 * p8(12) + p8(4 * 3 * 2) + p8(3 * 4);
  EXPECT_EQ(q.size(), 160 + actor_q + ve_q + 4);
  EXPECT_EQ(imbrt::le::u32(std::as_bytes(std::span(q)), 160 + 8), actor_q);
  EXPECT_EQ(actor_q % 8, 0u);
}

TEST(UpgradeBlob, V1BecomesTheV2EncodingWithTheSameValues) {
  for (NumberType type : {NumberType::float32, NumberType::fixed16}) {
    const HostBlob b = blobtest::make_small_blob(type);
    const auto v1 = imb::encode_blob(b, 1);
    const auto v2 = imb::encode_blob(b);
    ASSERT_NE(v1, v2);
    EXPECT_EQ(imb::upgrade_blob(v1, "v1"), v2);
    EXPECT_EQ(imb::upgrade_blob(v2, "v2"), v2);  // already current: unchanged
    HostBlob from_v1, from_v2;
    ASSERT_EQ(imb::decode_blob(v1, from_v1), imbrt::Status::ok);
    ASSERT_EQ(imb::decode_blob(v2, from_v2), imbrt::Status::ok);
    EXPECT_TRUE(imb::same_contents(from_v1, from_v2));
    from_v2.networks[0].layers[0].bias[0] += 1.0f;
    EXPECT_FALSE(imb::same_contents(from_v1, from_v2));  // the comparison can fail
  }
  auto broken = imb::encode_blob(blobtest::make_small_blob(NumberType::float32), 1);
  broken[200] ^= 1;
  EXPECT_THROW(imb::upgrade_blob(broken, "broken"), std::runtime_error);
}

TEST(DecodeBlob, RoundTripsToIdenticalBytes) {
  for (NumberType type : {NumberType::float32, NumberType::fixed16}) {
    for (std::uint16_t version : {1, 2}) {
      const auto bytes = imb::encode_blob(blobtest::make_small_blob(type), version);
      HostBlob decoded;
      ASSERT_EQ(imb::decode_blob(bytes, decoded), imbrt::Status::ok);
      EXPECT_EQ(imb::encode_blob(decoded, version), bytes);
    }
  }
}

TEST(DecodeBlob, FixedBlobGetsDequantisedFloats) {
  const HostBlob b = blobtest::make_small_blob(NumberType::fixed16);
  HostBlob decoded;
  ASSERT_EQ(imb::decode_blob(imb::encode_blob(b), decoded), imbrt::Status::ok);
  const auto& l0 = decoded.networks[0].layers[0];
  EXPECT_FLOAT_EQ(l0.weight[3], std::ldexp(static_cast<float>(l0.weight_q[3]), -l0.weight_frac_bits));
  const int acc_frac = decoded.networks[0].input_frac_bits + l0.weight_frac_bits;
  EXPECT_FLOAT_EQ(l0.bias[1], std::ldexp(static_cast<float>(l0.bias_q[1]), -acc_frac));
}

TEST(DecodeBlob, ReportsCoreStatusAndLeavesOutputUntouched) {
  const auto bytes = imb::encode_blob(blobtest::make_small_blob(NumberType::float32));
  HostBlob out;
  out.provenance = "unchanged";
  EXPECT_EQ(imb::decode_blob(blobtest::with_byte_flipped(bytes, 200), out), imbrt::Status::crc_mismatch);
  EXPECT_EQ(imb::decode_blob(std::span(bytes).first(bytes.size() - 1), out), imbrt::Status::truncated);
  auto bad_magic = bytes;
  bad_magic[0] = 'X';
  EXPECT_EQ(imb::decode_blob(bad_magic, out), imbrt::Status::bad_magic);
  EXPECT_EQ(out.provenance, "unchanged");
}

TEST(EncodeBlob, RefusesInconsistentHostBlobs) {
  auto b = blobtest::make_small_blob(NumberType::float32);
  b.networks[0].layers[0].weight.pop_back();
  EXPECT_THROW(imb::encode_blob(b), std::invalid_argument);
  b = blobtest::make_small_blob(NumberType::float32);
  b.networks[0].layers[1].in = 4;  // breaks the layer chain
  EXPECT_THROW(imb::encode_blob(b), std::invalid_argument);
  b = blobtest::make_small_blob(NumberType::float32);
  b.plant_id = std::string(17, 'x');
  EXPECT_THROW(imb::encode_blob(b), std::invalid_argument);
  b = blobtest::make_small_blob(NumberType::fixed16);
  b.networks[1].layers[0].output_frac_bits = 16;
  EXPECT_THROW(imb::encode_blob(b), std::invalid_argument);
  b.networks.clear();
  EXPECT_THROW(imb::encode_blob(b), std::invalid_argument);
}

TEST(FileIo, WritesReadsAndNamesThePathOnError) {
  const auto dir = blobtest::temp_dir("FileIo");
  const std::vector<std::uint8_t> bytes = {1, 2, 3, 0, 255};
  imb::write_file(dir + "/x.bin", bytes);
  EXPECT_EQ(imb::read_file(dir + "/x.bin"), bytes);
  try {
    imb::read_file(dir + "/missing.imb");
    FAIL() << "expected an exception";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("missing.imb"), std::string::npos);
  }
  try {
    imb::write_file(dir + "/no/such/dir/x.bin", bytes);
    FAIL() << "expected an exception";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("/no/such/dir/x.bin"), std::string::npos) << e.what();
  }
}

TEST(ExampleData, CommittedBlobsAreValidAndTheFloatOneIsSeedOne) {
  // tests/data/README.md: `imb blob example tests/data/example_actor_float.imb --seed 1`
  // (the CLI tests regenerate both files with the real commands and compare).
  const auto committed = imb::read_file(std::string(IMB_TEST_DATA_DIR) + "/example_actor_float.imb");
  EXPECT_EQ(committed, imb::encode_blob(imb::make_example_blob(1)));
  EXPECT_NE(committed, imb::encode_blob(imb::make_example_blob(2)));
  HostBlob decoded;
  ASSERT_EQ(imb::decode_blob(committed, decoded), imbrt::Status::ok);
  ASSERT_EQ(decoded.networks.size(), 3u);
  const auto fixed = imb::read_file(std::string(IMB_TEST_DATA_DIR) + "/example_actor_fixed.imb");
  HostBlob fixed_decoded;
  ASSERT_EQ(imb::decode_blob(fixed, fixed_decoded), imbrt::Status::ok);
  EXPECT_EQ(fixed_decoded.number_type, NumberType::fixed16);
}

}  // namespace

namespace {

TEST(EncodeBlob, VeBoundRoundTripsThroughCore) {
  for (NumberType type : {NumberType::float32, NumberType::fixed16}) {
    HostBlob b = blobtest::make_small_blob(type);
    b.ve_bound = {1e-4f, 0.0f, 2.5e-3f};  // the small VE has 3 outputs
    const auto bytes = imb::encode_blob(b);
    imbrt::BlobView v;
    ASSERT_EQ(parse(bytes, v), imbrt::Status::ok);
    expect_view_matches(v, b);
    ASSERT_EQ(v.metadata.ve_bound_dim, 3);
    for (int k = 0; k < 3; ++k) EXPECT_EQ(v.metadata.ve_bound[k], b.ve_bound[k]);
    HostBlob decoded;
    ASSERT_EQ(imb::decode_blob(bytes, decoded), imbrt::Status::ok);
    EXPECT_EQ(decoded.ve_bound, b.ve_bound);
    EXPECT_EQ(imb::encode_blob(decoded), bytes);
  }
}

TEST(EncodeBlob, RefusesABoundTheReaderWouldRefuse) {
  auto with_bound = [](std::vector<float> bound, bool keep_ve = true) {
    HostBlob b = blobtest::make_small_blob(NumberType::float32);
    if (!keep_ve) b.networks.erase(b.networks.begin() + 1);
    b.ve_bound = std::move(bound);
    return b;
  };
  EXPECT_THROW(imb::encode_blob(with_bound({1e-4f, 1e-4f})), std::invalid_argument);                // not the VE's 3
  EXPECT_THROW(imb::encode_blob(with_bound({1e-4f, -1e-4f, 1e-4f})), std::invalid_argument);       // negative
  EXPECT_THROW(imb::encode_blob(with_bound({1e-4f, std::nanf(""), 1e-4f})), std::invalid_argument);  // NaN
  EXPECT_NO_THROW(imb::encode_blob(with_bound({1e-4f, 1e-4f, 1e-4f})));
  HostBlob no_ve = with_bound({1e-4f, 1e-4f, 1e-4f});
  no_ve.networks.erase(no_ve.networks.begin() + 1);
  ASSERT_EQ(no_ve.find(imbrt::Role::ve), nullptr);
  EXPECT_THROW(imb::encode_blob(no_ve), std::invalid_argument);
}

}  // namespace
