// The decoder against crafted malformed input: each bad frame is dropped and
// counted under its reason, nothing else is counted, and the next good frame
// is accepted. Counters always add up.
#include <gtest/gtest.h>

#include "tests/link/link_test_util.hpp"

namespace {

using namespace link_test;
constexpr std::uint32_t kSession = 0xA5A5A5A5u;
constexpr auto kSample = static_cast<std::uint8_t>(MsgType::sensor_sample);

Bytes sample_payload() { return Bytes(SensorSampleMsg::kPayloadBytes, std::byte{0x11}); }

// A device with an open session; `good()` is the host's next valid frame.
struct Device {
  LinkSender host;
  LinkReceiver rx{Role::device};
  Device() {
    host.start(kSession);
    EXPECT_EQ(feed(rx, encoded(host, host_hello())).events, std::vector<LinkEvent>{LinkEvent::session_opened});
  }
  Bytes good() { return encoded(host, SensorSampleMsg{}); }
  // The next sequence the host would use, for hand-built frames.
  std::uint16_t seq() { return host.next_sequence(); }
};

void expect_counts_add_up(const LinkCounters& c) {
  EXPECT_EQ(c.frames_seen, c.frames_accepted + c.dropped_total());
}

// Feeds `bad` then a good frame: exactly one drop, under `reason`, then the
// good frame is accepted.
void expect_dropped_then_recovers(Device& d, const Bytes& bad, DropReason reason) {
  const LinkCounters before = d.rx.counters();
  const Fed f = feed(d.rx, bad);
  ASSERT_EQ(f.drops.size(), 1u);
  EXPECT_EQ(f.drops[0], reason) << to_string(f.drops[0]) << " instead of " << to_string(reason);
  EXPECT_TRUE(f.accepted.empty());
  EXPECT_EQ(d.rx.counters().dropped_by(reason), before.dropped_by(reason) + 1);
  EXPECT_EQ(d.rx.counters().dropped_total(), before.dropped_total() + 1);
  const Fed next = feed(d.rx, d.good());
  EXPECT_EQ(next.accepted, std::vector<MsgType>{MsgType::sensor_sample});
  EXPECT_TRUE(next.drops.empty());
  expect_counts_add_up(d.rx.counters());
}

TEST(LinkDecoder, BadCrc) {
  Device d;
  expect_dropped_then_recovers(d, cobs(raw_frame(1, kSample, d.seq(), kSession, sample_payload(), true)),
                               DropReason::bad_crc);
}

TEST(LinkDecoder, EveryBitFlipOfAFrameIsCaught) {
  Device d;
  const Bytes raw = raw_frame(1, kSample, 1000, kSession, sample_payload());
  for (std::size_t bit = 0; bit < raw.size() * 8; ++bit) {
    Bytes flipped = raw;
    flipped[bit / 8] ^= static_cast<std::byte>(1u << (bit % 8));
    const Fed f = feed(d.rx, cobs(flipped));
    ASSERT_EQ(f.drops.size(), 1u) << bit;
    ASSERT_TRUE(f.accepted.empty()) << bit;
  }
  EXPECT_EQ(d.rx.counters().dropped_by(DropReason::bad_crc), raw.size() * 8);
}

TEST(LinkDecoder, TruncatedFrame) {
  Device d;
  const Bytes raw = raw_frame(1, kSample, d.seq(), kSession, sample_payload());
  expect_dropped_then_recovers(d, cobs(Bytes(raw.begin(), raw.end() - 3)), DropReason::bad_crc);
  expect_dropped_then_recovers(d, cobs(Bytes(raw.begin(), raw.begin() + 11)), DropReason::too_short);
  // Cut on the wire inside a COBS block: the delimiter arrives too early.
  expect_dropped_then_recovers(d, bytes({0x06, 0x01, 0x02, 0x00}), DropReason::bad_cobs);
}

TEST(LinkDecoder, ZeroLengthFrame) {
  Device d;
  expect_dropped_then_recovers(d, bytes({0x01, 0x00}), DropReason::too_short);
  // Lone delimiters are idle fill, not frames.
  const LinkCounters before = d.rx.counters();
  const Fed f = feed(d.rx, bytes({0x00, 0x00, 0x00}));
  EXPECT_TRUE(f.events.empty());
  EXPECT_EQ(d.rx.counters().idle_delimiters, before.idle_delimiters + 3);
  EXPECT_EQ(d.rx.counters().frames_seen, before.frames_seen);
}

TEST(LinkDecoder, OverLongFrame) {
  Device d;
  // One byte past the largest frame: a blob chunk of 257 data bytes.
  Bytes payload(kChunkHeaderBytes + kMaxChunkData + 1, std::byte{0x22});
  imbrt::le::put_u16(payload, 4, static_cast<std::uint16_t>(kMaxChunkData + 1));
  const Bytes raw = raw_frame(1, static_cast<std::uint8_t>(MsgType::blob_chunk), d.seq(), kSession, payload);
  ASSERT_EQ(raw.size(), kMaxFrameBytes + 1);
  expect_dropped_then_recovers(d, cobs(raw), DropReason::too_long);
  // An endless run without a delimiter costs one buffer, then one drop.
  expect_dropped_then_recovers(d, concat({Bytes(100000, std::byte{0x37}), bytes({0x00})}), DropReason::too_long);
}

TEST(LinkDecoder, LargestFrameIsAccepted) {
  Device d;
  Bytes data(kMaxChunkData, std::byte{0});
  BlobChunkMsg c;
  c.data = data;
  const Bytes enc = encoded(d.host, c);
  EXPECT_EQ(enc.size(), kMaxEncodedBytes - 1);  // all-zero data: the worst case is a run of 254 non-zeros
  EXPECT_EQ(feed(d.rx, enc).accepted, std::vector<MsgType>{MsgType::blob_chunk});
}

TEST(LinkDecoder, BadVersion) {
  Device d;
  expect_dropped_then_recovers(d, cobs(raw_frame(2, kSample, d.seq(), kSession, sample_payload())),
                               DropReason::bad_version);
}

TEST(LinkDecoder, UnknownType) {
  Device d;
  expect_dropped_then_recovers(d, cobs(raw_frame(1, 0x42, d.seq(), kSession, sample_payload())),
                               DropReason::unknown_type);
  expect_dropped_then_recovers(d, cobs(raw_frame(1, 0x00, d.seq(), kSession, sample_payload())),
                               DropReason::unknown_type);
}

TEST(LinkDecoder, WrongLengthForType) {
  Device d;
  Bytes shorter = sample_payload();
  shorter.pop_back();
  expect_dropped_then_recovers(d, cobs(raw_frame(1, kSample, d.seq(), kSession, shorter)), DropReason::bad_length);
  // A blob chunk whose length field disagrees with its payload.
  Bytes chunk(kChunkHeaderBytes + 10, std::byte{0x01});
  imbrt::le::put_u16(chunk, 4, 11);
  expect_dropped_then_recovers(
      d, cobs(raw_frame(1, static_cast<std::uint8_t>(MsgType::blob_chunk), d.seq(), kSession, chunk)),
      DropReason::bad_length);
}

TEST(LinkDecoder, WrongDirection) {
  Device d;
  // An actuator command is only ever sent by a device.
  expect_dropped_then_recovers(
      d, cobs(raw_frame(1, static_cast<std::uint8_t>(MsgType::actuator_command), d.seq(), kSession, Bytes(12))),
      DropReason::bad_direction);
  // A HELLO that claims to come from a device.
  Payload p{};
  device_hello().write(p);
  expect_dropped_then_recovers(
      d, cobs(raw_frame(1, 0x01, d.seq(), 0x1234u, Bytes(p.begin(), p.begin() + HelloMsg::kPayloadBytes))),
      DropReason::bad_direction);
}

TEST(LinkDecoder, ReplayedAndOldSequence) {
  Device d;
  const Bytes first = d.good();
  EXPECT_EQ(feed(d.rx, first).accepted.size(), 1u);
  expect_dropped_then_recovers(d, first, DropReason::replayed);  // a duplicate
  const Bytes older = cobs(raw_frame(1, kSample, static_cast<std::uint16_t>(d.seq() - 5), kSession, sample_payload()));
  expect_dropped_then_recovers(d, older, DropReason::replayed);
  // Across the 16-bit wrap: 0xFFFF is older than 0x0003.
  LinkSender h;
  LinkReceiver rx(Role::device);
  h.start(kSession);
  feed(rx, encoded(h, host_hello()));
  EXPECT_EQ(feed(rx, cobs(raw_frame(1, kSample, 0xFFFE, kSession, sample_payload()))).drops,
            std::vector<DropReason>{DropReason::replayed});  // half the range behind the HELLO's 0
  EXPECT_EQ(feed(rx, cobs(raw_frame(1, kSample, 0x7FFF, kSession, sample_payload()))).accepted.size(), 1u);
  EXPECT_EQ(feed(rx, cobs(raw_frame(1, kSample, 0xFFFE, kSession, sample_payload()))).accepted.size(), 1u);
  EXPECT_EQ(feed(rx, cobs(raw_frame(1, kSample, 0x0003, kSession, sample_payload()))).accepted.size(), 1u);
  EXPECT_EQ(feed(rx, cobs(raw_frame(1, kSample, 0xFFFF, kSession, sample_payload()))).drops,
            std::vector<DropReason>{DropReason::replayed});
}

TEST(LinkDecoder, GarbageBetweenFrames) {
  Device d;
  // Line noise without a zero: the next frame's leading delimiter closes it.
  const Fed f = feed(d.rx, concat({bytes({0x13, 0x37, 0xFF, 0x42, 0x99}), d.good()}));
  EXPECT_EQ(f.drops.size(), 1u);
  EXPECT_EQ(f.accepted, std::vector<MsgType>{MsgType::sensor_sample});
  // Noise with zeros in it: each piece is dropped, the frame still arrives.
  const Fed g = feed(d.rx, concat({bytes({0x05, 0x00, 0x07, 0x08, 0x00, 0x00, 0x02}), d.good()}));
  EXPECT_EQ(g.drops.size(), 3u);
  EXPECT_EQ(g.accepted, std::vector<MsgType>{MsgType::sensor_sample});
  expect_counts_add_up(d.rx.counters());
}

TEST(LinkDecoder, NoSessionYet) {
  LinkSender host;
  host.start(kSession);
  LinkReceiver rx(Role::device);
  const Fed f = feed(rx, encoded(host, SensorSampleMsg{}));
  EXPECT_EQ(f.drops, std::vector<DropReason>{DropReason::no_session});
}

TEST(LinkDecoder, ACleanStreamHasNoDrops) {
  Device d;
  Bytes stream;
  for (int i = 0; i < 500; ++i) stream = concat({stream, d.good(), encoded(d.host, HeartbeatMsg{std::uint32_t(i), 0})});
  const Fed f = feed(d.rx, stream);
  EXPECT_EQ(f.accepted.size(), 1000u);
  EXPECT_EQ(d.rx.counters().dropped_total(), 0u);
  expect_counts_add_up(d.rx.counters());
}

}  // namespace
