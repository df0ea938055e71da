// parse_blob's metadata ranges and text rules (docs/blob-format.md,
// "Metadata"): every bound on both sides, UTF-8 and padding of plant_id and
// provenance, the committed blobs, and configure_from_blob never wrapping.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <fstream>
#include <iterator>
#include <limits>
#include <string>

#include "core/blob/blob_reader.hpp"
#include "core/plants/cartpole/runtime.hpp"
#include "tests/core/blob/test_blob_builder.hpp"

namespace imbrt {
using namespace cartpole;  // the plant these tests run
namespace {

using test::Bytes;
using test::TestBlob;

// The 3-network fallback-only blob keeps these tests fast.
TestBlob small_blob() {
  TestBlob t = test::cartpole_float_blob(21);
  t.networks = {t.networks[2]};
  return t;
}

template <class Edit>
Status parse_with(Edit edit) {
  TestBlob t = small_blob();
  edit(t);
  const Bytes bytes = test::encode(t);
  BlobView view;
  return parse_blob(test::as_span(bytes), view);
}

Status parse_period(std::uint32_t us) {
  return parse_with([&](TestBlob& t) { t.control_period_us = us; });
}
Status parse_horizon(std::uint16_t steps) {
  return parse_with([&](TestBlob& t) { t.bridge_horizon_steps = steps; });
}
Status parse_scale(float s) {
  return parse_with([&](TestBlob& t) { t.action_scale = s; });
}
Status parse_plant_id(const std::string& id) {
  return parse_with([&](TestBlob& t) { t.plant_id = id; });
}
Status parse_provenance(const std::string& p) {
  return parse_with([&](TestBlob& t) { t.provenance = p; });
}

TEST(BlobMetadata, ControlPeriodBounds) {
  EXPECT_EQ(parse_period(blob::kMinControlPeriodUs), Status::ok);
  EXPECT_EQ(parse_period(blob::kMaxControlPeriodUs), Status::ok);
  EXPECT_EQ(parse_period(blob::kMinControlPeriodUs - 1), Status::bad_metadata);
  EXPECT_EQ(parse_period(blob::kMaxControlPeriodUs + 1), Status::bad_metadata);
  EXPECT_EQ(parse_period(0), Status::bad_metadata);
  EXPECT_EQ(parse_period(0xFFFFFFFFu), Status::bad_metadata);
}

TEST(BlobMetadata, BridgeHorizonBounds) {
  EXPECT_EQ(parse_horizon(0), Status::ok);  // no bridging
  EXPECT_EQ(parse_horizon(blob::kMaxBridgeHorizonSteps), Status::ok);
  EXPECT_EQ(parse_horizon(blob::kMaxBridgeHorizonSteps + 1), Status::bad_metadata);
  EXPECT_EQ(parse_horizon(0xFFFF), Status::bad_metadata);
}

TEST(BlobMetadata, ActionScaleMustBeFiniteAndPositive) {
  const float inf = std::numeric_limits<float>::infinity();
  EXPECT_EQ(parse_scale(std::numeric_limits<float>::denorm_min()), Status::ok);
  EXPECT_EQ(parse_scale(std::numeric_limits<float>::max()), Status::ok);
  EXPECT_EQ(parse_scale(0.0f), Status::bad_metadata);
  EXPECT_EQ(parse_scale(-0.0f), Status::bad_metadata);
  EXPECT_EQ(parse_scale(-10.0f), Status::bad_metadata);
  EXPECT_EQ(parse_scale(-std::numeric_limits<float>::denorm_min()), Status::bad_metadata);
  EXPECT_EQ(parse_scale(inf), Status::non_finite);
  EXPECT_EQ(parse_scale(-inf), Status::non_finite);
  EXPECT_EQ(parse_scale(std::nanf("")), Status::non_finite);
}

TEST(BlobMetadata, PlantIdIsPrintableUtf8) {
  EXPECT_EQ(parse_plant_id("cartpole"), Status::ok);
  EXPECT_EQ(parse_plant_id("Wagen-\xC3\xBC"), Status::ok);                 // U+00FC, 2 bytes
  EXPECT_EQ(parse_plant_id("\xE2\x82\xAC-\xF0\x9F\x9A\x80"), Status::ok);  // U+20AC, U+1F680
  EXPECT_EQ(parse_plant_id("0123456789abcd\xC3\xBC"), Status::ok);         // full field, ends in a 2-byte sequence
  EXPECT_EQ(parse_plant_id("\xEF\xBF\xBF"), Status::ok);                   // U+FFFF (a noncharacter, still UTF-8)
  EXPECT_EQ(parse_plant_id("\xF4\x8F\xBF\xBF"), Status::ok);               // U+10FFFF, the last code point
  const char* bad[] = {
      "",                          // empty: a plant must be named
      "cart\xFFpole",              // never valid in UTF-8
      "\x80",                      // lone continuation byte
      "\xC0\xAF", "\xC1\xBF",      // overlong 2-byte forms
      "\xE0\x80\xAF",              // overlong 3-byte form
      "\xF0\x80\x80\xAF",          // overlong 4-byte form
      "\xED\xA0\x80",              // surrogate U+D800
      "\xED\xBF\xBF",              // surrogate U+DFFF
      "\xF4\x90\x80\x80",          // U+110000, beyond Unicode
      "\xF5\x80\x80\x80",          // lead byte beyond U+10FFFF
      "cart\xC3",                  // sequence cut by the padding
      "0123456789abcde\xC3",       // sequence cut by the end of the field
      "\xE2\x82",                  // 3-byte sequence with 2 bytes
      "\xE2\x28\xA1",              // bad continuation byte
      "cart\tpole", "cart\npole",  // control characters
      "cart\x7Fpole",              // DEL
      "\x1B[31mred",               // terminal escape
  };
  for (const char* id : bad) EXPECT_EQ(parse_plant_id(id), Status::bad_text) << '"' << id << '"';
}

TEST(BlobMetadata, TextPaddingMustBeAllNul) {
  // "cartpole", NUL, then a stray byte: a reader stopping at the first NUL
  // and one reading the whole field would disagree, so it is refused.
  EXPECT_EQ(parse_plant_id(std::string("cartpole\0x", 10)), Status::bad_text);
  EXPECT_EQ(parse_provenance(std::string("run\0\0\0!", 7)), Status::bad_text);
  EXPECT_EQ(parse_plant_id(std::string("\0cartpole", 9)), Status::bad_text);  // empty, then garbage
}

TEST(BlobMetadata, ProvenanceMayBeEmptyButMustBePrintableUtf8) {
  EXPECT_EQ(parse_provenance(""), Status::ok);
  EXPECT_EQ(parse_provenance(std::string(96, 'p')), Status::ok);
  EXPECT_EQ(parse_provenance("imb train seed=10 \xC2\xB5s"), Status::ok);
  EXPECT_EQ(parse_provenance("seed=10 \xFE"), Status::bad_text);
  EXPECT_EQ(parse_provenance("line one\nline two"), Status::bad_text);
}

TEST(BlobMetadata, MetadataIsCheckedBeforeTheNetworkRecords) {
  // A blob with both a bad role and a bad period reports the metadata first
  // (docs/blob-format.md, "Validation", step 7 before step 8).
  EXPECT_EQ(parse_with([](TestBlob& t) {
              t.control_period_us = 0;
              t.networks[0].role = static_cast<Role>(9);
            }),
            Status::bad_metadata);
}

TEST(BlobMetadata, CommittedBlobsStillLoad) {
  for (const char* name : {"example_actor_float.imb", "example_actor_fixed.imb", "trained_cartpole.imb"}) {
    std::ifstream in(std::string(IMBRT_TEST_DATA_DIR) + "/" + name, std::ios::binary);
    ASSERT_TRUE(in) << name;
    const Bytes bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    BlobView view;
    EXPECT_EQ(parse_blob(test::as_span(bytes), view), Status::ok) << name;
  }
}

TEST(ConfigureFromBlob, HorizonsSaturateInsteadOfWrapping) {
  BlobMetadata m;
  m.control_period_us = 1u << 28;  // unvalidated: 2^28 µs × 16 steps = 2^32 ticks
  m.bridge_horizon_steps = 16;
  const ControlConfig cfg = configure_from_blob(ControlConfig{}, m);
  EXPECT_EQ(cfg.period_ticks, 1u << 28);
  EXPECT_EQ(cfg.failsafe.bridge_horizon_ticks, 0xFFFFFFFFu);
  EXPECT_EQ(cfg.failsafe.stop_horizon_ticks, 0xFFFFFFFFu);
  EXPECT_GE(cfg.failsafe.stop_horizon_ticks, cfg.failsafe.bridge_horizon_ticks);
}

TEST(ConfigureFromBlob, LargestValidMetadataFitsWithHalfTheTickRangeToSpare) {
  BlobMetadata m;
  m.control_period_us = blob::kMaxControlPeriodUs;
  m.bridge_horizon_steps = blob::kMaxBridgeHorizonSteps;
  const ControlConfig base{};
  const ControlConfig cfg = configure_from_blob(base, m);
  const std::uint64_t want = std::uint64_t{blob::kMaxControlPeriodUs} * blob::kMaxBridgeHorizonSteps;
  EXPECT_EQ(cfg.failsafe.bridge_horizon_ticks, want);
  EXPECT_LT(want, std::uint64_t{1} << 31);
  EXPECT_EQ(cfg.failsafe.stop_horizon_ticks - cfg.failsafe.bridge_horizon_ticks,
            base.failsafe.stop_horizon_ticks - base.failsafe.bridge_horizon_ticks);
}

}  // namespace
}  // namespace imbrt
