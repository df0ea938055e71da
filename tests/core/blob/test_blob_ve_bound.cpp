// The VE's calibrated error bound in the metadata (docs/blob-format.md, "VE
// error bound"): a good bound round-trips and moves the records; every
// malformed one is refused with its status; configure_from_blob turns it into
// the validator's residual bound, and a blob without one keeps the default.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <fstream>
#include <iterator>
#include <limits>
#include <string>

#include "core/blob/blob_reader.hpp"
#include "core/blob/load_network.hpp"
#include "core/plants/cartpole/runtime.hpp"
#include "tests/core/blob/test_blob_builder.hpp"

namespace imbrt {
using namespace cartpole;
namespace {

using test::Bytes;
using test::TestBlob;

constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();
constexpr float kInf = std::numeric_limits<float>::infinity();

TestBlob bound_blob(std::vector<float> bound = {1e-4f, 2e-4f, 5e-5f, 3e-4f}) {
  TestBlob t = test::cartpole_float_blob(31);
  t.ve_bound = std::move(bound);
  return t;
}

Status parse(const Bytes& b, BlobView& view) { return parse_blob(test::as_span(b), view); }
Status parse(const Bytes& b) {
  BlobView view;
  return parse(b, view);
}
Status parse(const TestBlob& t) { return parse(test::encode(t)); }

TEST(VeBound, RoundTripsAndMovesTheRecords) {
  const TestBlob t = bound_blob();
  const Bytes bytes = test::encode(t);
  BlobView v;
  ASSERT_EQ(parse(bytes, v), Status::ok);
  ASSERT_EQ(v.metadata.ve_bound_dim, 4);
  for (int k = 0; k < 4; ++k) EXPECT_EQ(v.metadata.ve_bound[k], t.ve_bound[k]);
  for (int k = 4; k < blob::kMaxVeBoundDim; ++k) EXPECT_EQ(v.metadata.ve_bound[k], 0.0f);
  EXPECT_EQ(le::u32(test::as_span(bytes), blob::header::kMetadataSize), 144u);  // 128 + 16
  EXPECT_EQ(v.networks[0].input_offset.data() - test::as_span(bytes).data(),
            static_cast<std::ptrdiff_t>(176 + 16 + 8 * 3));  // records start at 176
  // The networks read the same as in the blob without a bound.
  TestBlob plain = t;
  plain.ve_bound.clear();
  const Bytes plain_bytes = test::encode(plain);
  BlobView pv;
  ASSERT_EQ(parse(plain_bytes, pv), Status::ok);
  EXPECT_EQ(pv.metadata.ve_bound_dim, 0);
  for (int n = 0; n < 3; ++n) {
    ASSERT_EQ(v.networks[n].layer_count, pv.networks[n].layer_count);
    for (int l = 0; l < v.networks[n].layer_count; ++l)
      EXPECT_TRUE(std::equal(v.networks[n].layers[l].weight.begin(), v.networks[n].layers[l].weight.end(),
                             pv.networks[n].layers[l].weight.begin(), pv.networks[n].layers[l].weight.end()));
  }
}

TEST(VeBound, ZeroAndMinusZeroEntriesAreValid) {
  EXPECT_EQ(parse(bound_blob({0.0f, -0.0f, 1e-3f, 0.0f})), Status::ok);
  EXPECT_EQ(parse(bound_blob({0.0f, 0.0f, 0.0f, 0.0f})), Status::ok);
}

TEST(VeBound, BadValuesAreRefused) {
  EXPECT_EQ(parse(bound_blob({1e-4f, kNaN, 1e-4f, 1e-4f})), Status::bad_ve_bound);
  EXPECT_EQ(parse(bound_blob({1e-4f, 1e-4f, kInf, 1e-4f})), Status::bad_ve_bound);
  EXPECT_EQ(parse(bound_blob({-1e-4f, 1e-4f, 1e-4f, 1e-4f})), Status::bad_ve_bound);
  EXPECT_EQ(parse(bound_blob({1e-4f, 1e-4f, 1e-4f, -std::numeric_limits<float>::denorm_min()})),
            Status::bad_ve_bound);
}

TEST(VeBound, DimensionMustBeTheVesOutputDimension) {
  EXPECT_EQ(parse(bound_blob({1e-4f, 1e-4f, 1e-4f})), Status::bad_ve_bound);
  EXPECT_EQ(parse(bound_blob({1e-4f, 1e-4f, 1e-4f, 1e-4f, 1e-4f})), Status::bad_ve_bound);
  TestBlob no_ve = bound_blob();
  no_ve.networks.erase(no_ve.networks.begin() + 1);  // actor, fallback
  EXPECT_EQ(parse(no_ve), Status::bad_ve_bound);
  EXPECT_EQ(parse(bound_blob(std::vector<float>(blob::kMaxVeBoundDim + 1, 1e-4f))), Status::bad_ve_bound);
}

TEST(VeBound, BlockFramingIsChecked) {
  const Bytes good = test::encode(bound_blob({1e-4f, 1e-4f, 1e-4f}));  // 12 bytes + 4 of padding
  auto crafted = [&](auto edit) {
    Bytes b = good;
    edit(b);
    test::reseal(b);
    return parse(b);
  };
  auto put32 = [](Bytes& b, std::size_t at, std::uint32_t v) {
    for (int k = 0; k < 4; ++k) b[at + k] = static_cast<std::uint8_t>(v >> (8 * k));
  };
  EXPECT_EQ(crafted([](Bytes& b) { b[32 + 128 + 12] = 1; }), Status::bad_header);   // padding not zero
  EXPECT_EQ(crafted([&](Bytes& b) { put32(b, 16, 128); }), Status::bad_header);     // size without the block
  EXPECT_EQ(crafted([&](Bytes& b) { put32(b, 16, 128 + 12); }), Status::bad_header);  // unpadded size
  EXPECT_EQ(crafted([](Bytes& b) { b[32 + 22] = 0; }), Status::bad_header);         // dim 0, block present
  // A dimension whose block would run past the CRC: truncated, not a read past the end.
  TestBlob small = test::cartpole_float_blob(31);
  small.networks = {small.networks[2]};  // the fallback: 248 bytes in all
  Bytes b = test::encode(small);
  b[32 + 22] = 100;
  put32(b, 16, 128 + 400);
  test::reseal(b);
  EXPECT_EQ(parse(b), Status::truncated);
}

TEST(VeBound, ValidateBlobAndFindNetworkUseTheMovedRecords) {
  const Bytes bytes = test::encode(bound_blob());
  BlobSummary summary;
  ASSERT_EQ(validate_blob(test::as_span(bytes), summary), Status::ok);
  NetworkView ve;
  ASSERT_EQ(find_network(test::as_span(bytes), summary, Role::ve, ve), Status::ok);
  EXPECT_EQ(ve.output_dim, 4);
  EXPECT_TRUE(ve.residual);
}

TEST(VeBoundRuntime, ABoundSetsTheResidualBound) {
  const Bytes bytes = test::encode(bound_blob({1e-4f, 3e-2f, 0.0f, 3e-3f}));
  CartpoleNetworks<float> nets;
  ASSERT_EQ(load_cartpole_networks(test::as_span(bytes), nets), Status::ok);
  const ControlConfig cfg = configure_from_blob(ControlConfig{}, nets.metadata);
  const StateVector& got = cfg.validator.residual_abs;
  EXPECT_EQ(got[0], Profile::kResidualFloorAbs[0]);        // 4e-4 below the floor
  EXPECT_EQ(got[1], Profile::kVeBoundSafety * 3e-2f);       // above it
  EXPECT_EQ(got[2], Profile::kResidualAbs[2]);              // 0: not calibrated, the default
  EXPECT_EQ(got[3], Profile::kResidualFloorAbs[3]);
  EXPECT_GT(Profile::kVeBoundSafety * 3e-2f, Profile::kResidualFloorAbs[1]);
}

TEST(VeBoundRuntime, NoBoundKeepsTheConfiguredBound) {
  ControlConfig base{};
  base.validator.residual_abs = {0.03f, 0.1f, 0.03f, 0.1f};
  const Bytes bytes = test::encode(test::cartpole_float_blob(31));
  CartpoleNetworks<float> nets;
  ASSERT_EQ(load_cartpole_networks(test::as_span(bytes), nets), Status::ok);
  EXPECT_EQ(configure_from_blob(base, nets.metadata).validator.residual_abs, base.validator.residual_abs);
  EXPECT_EQ(configure_from_blob(ControlConfig{}, nets.metadata).validator.residual_abs, Profile::kResidualAbs);
}

TEST(VeBoundRuntime, MetadataThatSkippedTheReaderCannotSetANonsenseBound) {
  BlobMetadata m;
  m.ve_bound_dim = 4;
  m.ve_bound = {kNaN, kInf, -1.0f, 1.0f};
  const StateVector got = configure_from_blob(ControlConfig{}, m).validator.residual_abs;
  EXPECT_EQ(got[0], Profile::kResidualAbs[0]);
  EXPECT_EQ(got[1], Profile::kResidualAbs[1]);
  EXPECT_EQ(got[2], Profile::kResidualAbs[2]);
  EXPECT_EQ(got[3], Profile::kVeBoundSafety * 1.0f);
  m.ve_bound_dim = 3;  // not the plant's state dimension
  EXPECT_EQ(configure_from_blob(ControlConfig{}, m).validator.residual_abs, Profile::kResidualAbs);
}

TEST(VeBoundRuntime, TheCommittedBlobHasNoBound) {
  std::ifstream in(std::string(IMBRT_TEST_DATA_DIR) + "/trained_cartpole.imb", std::ios::binary);
  ASSERT_TRUE(in);
  const Bytes bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  CartpoleNetworks<float> nets;
  ASSERT_EQ(load_cartpole_networks(test::as_span(bytes), nets), Status::ok);
  EXPECT_EQ(nets.metadata.ve_bound_dim, 0);
  EXPECT_EQ(configure_from_blob(ControlConfig{}, nets.metadata).validator.residual_abs, Profile::kResidualAbs);
}

}  // namespace
}  // namespace imbrt
