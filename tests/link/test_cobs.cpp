// COBS: known encodings, round trips of every length class, and the
// decoder's verdicts on a delimiter.
#include <gtest/gtest.h>

#include <random>

#include "core/link/cobs.hpp"
#include "tests/link/link_test_util.hpp"

namespace {

using namespace link_test;

Bytes decode_all(const Bytes& enc, CobsStep& last) {
  CobsDecoder d;
  Bytes out;
  for (std::byte b : enc) {
    const auto r = d.push(b);
    if (r.has_byte) out.push_back(r.byte);
    last = r.step;
  }
  return out;
}

TEST(Cobs, KnownEncodings) {
  // Cheshire & Baker's examples, with our trailing delimiter.
  EXPECT_EQ(cobs(bytes({0x00})), bytes({0x01, 0x01, 0x00}));
  EXPECT_EQ(cobs(bytes({0x00, 0x00})), bytes({0x01, 0x01, 0x01, 0x00}));
  EXPECT_EQ(cobs(bytes({0x11, 0x22, 0x00, 0x33})), bytes({0x03, 0x11, 0x22, 0x02, 0x33, 0x00}));
  EXPECT_EQ(cobs(bytes({0x11, 0x22, 0x33, 0x44})), bytes({0x05, 0x11, 0x22, 0x33, 0x44, 0x00}));
  EXPECT_EQ(cobs(bytes({0x11, 0x00, 0x00, 0x00})), bytes({0x02, 0x11, 0x01, 0x01, 0x01, 0x00}));
  Bytes run(254, std::byte{0x01});
  Bytes enc = cobs(run);
  ASSERT_EQ(enc.size(), 257u);  // FF, 254 bytes, 01, delimiter
  EXPECT_EQ(enc.front(), std::byte{0xFF});
  EXPECT_EQ(enc[255], std::byte{0x01});
}

TEST(Cobs, RoundTripsEveryLengthAndNeverEmitsZero) {
  std::mt19937 rng(7);
  for (std::size_t n = 0; n <= 600; ++n) {
    Bytes raw(n);
    for (auto& b : raw) b = static_cast<std::byte>(rng() % 4 == 0 ? 0 : rng() & 0xFF);
    const Bytes enc = cobs(raw);
    ASSERT_FALSE(enc.empty());
    ASSERT_LE(enc.size(), max_encoded_bytes(n));
    for (std::size_t i = 0; i + 1 < enc.size(); ++i) ASSERT_NE(enc[i], std::byte{0}) << n;
    ASSERT_EQ(enc.back(), std::byte{0});
    CobsStep last{};
    EXPECT_EQ(decode_all(enc, last), raw) << n;
    EXPECT_EQ(last, CobsStep::end) << n;
  }
}

TEST(Cobs, EncoderRefusesAShortBuffer) {
  Bytes raw(10, std::byte{1});
  Bytes out(max_encoded_bytes(10) - 1);
  EXPECT_EQ(cobs_encode(raw, out), 0u);
}

TEST(Cobs, DelimiterInsideABlockIsBad) {
  CobsStep last{};
  decode_all(bytes({0x05, 0x11, 0x22, 0x00}), last);
  EXPECT_EQ(last, CobsStep::bad_end);
  decode_all(bytes({0x00}), last);
  EXPECT_EQ(last, CobsStep::empty);
}

}  // namespace
