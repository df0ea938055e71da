// Every message type through a sender and the other side's receiver: the
// decoded message equals what was sent, and the bytes on the wire are the
// layout docs/link-protocol.md gives.
#include <gtest/gtest.h>

#include <cstring>

#include "core/plants/cartpole/profile.hpp"
#include "tests/link/link_test_util.hpp"

namespace {

using namespace link_test;
constexpr std::uint32_t kSession = 0x5EED0001u;

// A host → device link with its session open (the device took the HELLO).
struct HostToDevice {
  LinkSender tx;
  LinkReceiver rx{Role::device};
  HostToDevice() {
    tx.start(kSession);
    const Fed f = feed(rx, encoded(tx, host_hello()));
    EXPECT_EQ(f.events, std::vector<LinkEvent>{LinkEvent::session_opened});
  }
};

// A device → host link in the host's session.
struct DeviceToHost {
  LinkSender tx;
  LinkReceiver rx{Role::host};
  DeviceToHost() {
    rx.open_session(kSession);
    tx.start(kSession);
  }
};

template <class Link, class M>
M round_trip(Link& link, const M& m) {
  const Fed f = feed(link.rx, encoded(link.tx, m));
  EXPECT_EQ(f.events.size(), 1u);
  EXPECT_TRUE(f.drops.empty()) << (f.drops.empty() ? "" : to_string(f.drops[0]));
  M out{};
  EXPECT_EQ(decode_message(link.rx.frame(), out), DecodeStatus::ok);
  return out;
}

TEST(LinkMessages, HelloCarriesTheCompiledShapesAndPlant) {
  DeviceToHost link;
  HelloMsg h = device_hello();
  h.control_period_us = 20000;
  h.networks = {shape_of<imbrt::CartpoleActor<float>>(1), shape_of<imbrt::CartpoleVe<float>>(2),
                shape_of<imbrt::CartpoleFallback<float>>(3)};
  std::memcpy(h.plant_id.data(), "cartpole", 8);
  h.firmware_version = 7;
  const HelloMsg out = round_trip(link, h);
  EXPECT_EQ(out.role, Role::device);
  EXPECT_EQ(out.number_type, 0);
  EXPECT_EQ(out.max_frame_bytes, kMaxFrameBytes);
  EXPECT_EQ(out.control_period_us, 20000u);
  EXPECT_EQ(out.networks, h.networks);
  EXPECT_EQ(out.networks[0].layer_count, 3);
  EXPECT_EQ(out.networks[0].dims, (std::array<std::uint16_t, 9>{4, 64, 64, 1, 0, 0, 0, 0, 0}));
  EXPECT_EQ(out.networks[1].dims[0], 5);
  EXPECT_EQ(out.plant_id, h.plant_id);
  EXPECT_EQ(out.firmware_version, 7u);
}

TEST(LinkMessages, SensorSample) {
  HostToDevice link;
  SensorSampleMsg m;
  m.stamp = 0xFFF00000u;
  m.value = {0.5f, -1.25f, 0.03f, -0.0f};
  const SensorSampleMsg out = round_trip(link, m);
  EXPECT_EQ(out.stamp, m.stamp);
  EXPECT_EQ(std::memcmp(out.value.data(), m.value.data(), sizeof m.value), 0);
  EXPECT_EQ(link.rx.frame().header.sequence, 1);  // after the HELLO's 0
}

TEST(LinkMessages, ActuatorCommand) {
  DeviceToHost link;
  ActuatorCommandMsg m;
  m.tick = 123456;
  m.sample_sequence = 0xBEEF;
  m.sample_used = true;
  m.mode = 2;
  m.command = -0.75f;
  const ActuatorCommandMsg out = round_trip(link, m);
  EXPECT_EQ(out.tick, m.tick);
  EXPECT_EQ(out.sample_sequence, m.sample_sequence);
  EXPECT_TRUE(out.sample_used);
  EXPECT_EQ(out.mode, 2);
  EXPECT_EQ(out.command, -0.75f);
}

TEST(LinkMessages, HeartbeatBothWays) {
  HostToDevice down;
  const HeartbeatMsg a = round_trip(down, HeartbeatMsg{42, 3});
  EXPECT_EQ(a.tick, 42u);
  EXPECT_EQ(a.count, 3u);
  DeviceToHost up;
  const HeartbeatMsg b = round_trip(up, HeartbeatMsg{0xFFFFFFFFu, 9});
  EXPECT_EQ(b.tick, 0xFFFFFFFFu);
  EXPECT_EQ(b.count, 9u);
}

TEST(LinkMessages, Telemetry) {
  DeviceToHost link;
  TelemetryMsg m;
  m.mode = 1;
  m.last_verdict = 3;
  m.steps = 300;
  m.fallback_activations = 2;
  m.safe_stop_activations = 1;
  m.commands_sanitised = 4;
  m.frames_accepted = 601;
  for (std::size_t i = 0; i < m.frames_dropped.size(); ++i) m.frames_dropped[i] = static_cast<std::uint32_t>(10 + i);
  const TelemetryMsg out = round_trip(link, m);
  EXPECT_EQ(out.mode, 1);
  EXPECT_EQ(out.last_verdict, 3);
  EXPECT_EQ(out.steps, 300u);
  EXPECT_EQ(out.fallback_activations, 2u);
  EXPECT_EQ(out.safe_stop_activations, 1u);
  EXPECT_EQ(out.commands_sanitised, 4u);
  EXPECT_EQ(out.frames_accepted, 601u);
  EXPECT_EQ(out.frames_dropped, m.frames_dropped);
}

TEST(LinkMessages, BlobBeginChunkCommit) {
  HostToDevice link;
  const BlobBeginMsg b = round_trip(link, BlobBeginMsg{37000, 0xCAFEF00Du, 1});
  EXPECT_EQ(b.total_length, 37000u);
  EXPECT_EQ(b.blob_crc, 0xCAFEF00Du);
  EXPECT_EQ(b.slot, 1);

  Bytes data(kMaxChunkData);
  for (std::size_t i = 0; i < data.size(); ++i) data[i] = static_cast<std::byte>(i);  // includes zeros
  BlobChunkMsg c;
  c.offset = 512;
  c.data = data;
  c.chunk_crc = imbrt::crc32(data);
  const BlobChunkMsg out = round_trip(link, c);
  EXPECT_EQ(out.offset, 512u);
  EXPECT_EQ(out.chunk_crc, c.chunk_crc);
  EXPECT_EQ(Bytes(out.data.begin(), out.data.end()), data);

  const BlobCommitMsg m = round_trip(link, BlobCommitMsg{37000, 0x12345678u});
  EXPECT_EQ(m.total_length, 37000u);
  EXPECT_EQ(m.blob_crc, 0x12345678u);
}

TEST(LinkMessages, BlobChunkOfNoOrTooMuchDataDoesNotEncode) {
  LinkSender tx;
  tx.start(kSession);
  Bytes big(kMaxChunkData + 1);
  BlobChunkMsg c;
  EXPECT_TRUE(encoded(tx, c).empty());
  c.data = big;
  EXPECT_TRUE(encoded(tx, c).empty());
  EXPECT_EQ(tx.next_sequence(), 0);  // nothing was numbered
}

TEST(LinkMessages, AckAndNack) {
  DeviceToHost link;
  const AckMsg a = round_trip(link, AckMsg{static_cast<std::uint8_t>(MsgType::blob_chunk), NackReason::none, 17, 768});
  EXPECT_EQ(a.acked_type, static_cast<std::uint8_t>(MsgType::blob_chunk));
  EXPECT_EQ(a.acked_sequence, 17);
  EXPECT_EQ(a.detail, 768u);
  const NackMsg n = round_trip(link, NackMsg{7, NackReason::bad_chunk_crc, 18, 512});
  EXPECT_EQ(n.reason, NackReason::bad_chunk_crc);
  EXPECT_EQ(n.acked_sequence, 18);
  AckMsg wrong;
  EXPECT_EQ(decode_message(link.rx.frame(), wrong), DecodeStatus::wrong_type);  // it was a NACK
}

TEST(LinkMessages, WireLayoutOfASensorSample) {
  LinkSender tx;
  tx.start(0x04030201u);
  SensorSampleMsg m;
  m.stamp = 0x0A0B0C0Du;
  m.value = {1.0f, 0, 0, 0};
  EncodedFrame out{};
  Payload p{};
  m.write(p);
  std::array<std::byte, kMaxFrameBytes> raw{};
  const std::size_t n = seal_frame(FrameHeader{1, MsgType::sensor_sample, 0x0201, 0x04030201u},
                                   std::span<const std::byte>(p.data(), SensorSampleMsg::kPayloadBytes), raw);
  ASSERT_EQ(n, 32u);
  const Bytes head(raw.begin(), raw.begin() + 12);
  EXPECT_EQ(head, bytes({0x01, 0x02, 0x01, 0x02, 0x01, 0x02, 0x03, 0x04, 0x0D, 0x0C, 0x0B, 0x0A}));
  EXPECT_EQ(imbrt::le::u32(std::span<const std::byte>(raw.data(), n), 28),
            imbrt::crc32(std::span<const std::byte>(raw.data(), 28)));
  (void)out;
}

}  // namespace
