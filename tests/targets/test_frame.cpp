// Sensor frames: round trip, every single-bit flip caught by the CRC,
// duplicates and reordering caught by the sequence number (across its wrap),
// resynchronisation after a sender restart, and replays refused.
#include <gtest/gtest.h>

#include <vector>

#include "core/plants/cartpole/runtime.hpp"

namespace imbrt {
using namespace cartpole;  // the plant these tests run
namespace {

const StateVector kValue{0.25f, -1.5f, 0.0125f, 3.0f};

TEST(SensorFrame, RoundTrips) {
  FrameReceiver rx;
  SensorSample s;
  ASSERT_EQ(rx.receive(encode_sensor_frame(7, 123456, kValue), s), FrameVerdict::accepted);
  EXPECT_TRUE(s.present);
  EXPECT_EQ(s.sequence, 7u);
  EXPECT_EQ(s.stamp, 123456u);
  EXPECT_EQ(s.value, kValue);
}

TEST(SensorFrame, EverySingleBitFlipIsCaught) {
  const SensorFrameBytes good = encode_sensor_frame(1, 99, kValue);
  for (std::size_t bit = 0; bit < kSensorFrameBytes * 8; ++bit) {
    SensorFrameBytes f = good;
    f[bit / 8] ^= static_cast<std::byte>(1u << (bit % 8));
    FrameReceiver rx;
    SensorSample s;
    EXPECT_EQ(rx.receive(f, s), FrameVerdict::bad_crc) << bit;
    EXPECT_FALSE(s.present);
  }
}

TEST(SensorFrame, WrongSizeIsRefused) {
  const SensorFrameBytes good = encode_sensor_frame(1, 99, kValue);
  FrameReceiver rx;
  SensorSample s;
  EXPECT_EQ(rx.receive(std::span<const std::byte>(good.data(), 27), s), FrameVerdict::wrong_size);
}

TEST(SensorFrame, DuplicatesAndOlderFramesAreDropped) {
  FrameReceiver rx;
  SensorSample s;
  ASSERT_EQ(rx.receive(encode_sensor_frame(10, 0, kValue), s), FrameVerdict::accepted);
  EXPECT_EQ(rx.receive(encode_sensor_frame(10, 0, kValue), s), FrameVerdict::duplicate);
  EXPECT_EQ(rx.receive(encode_sensor_frame(9, 0, kValue), s), FrameVerdict::out_of_order);
  EXPECT_EQ(rx.receive(encode_sensor_frame(12, 0, kValue), s), FrameVerdict::accepted);
  EXPECT_EQ(rx.receive(encode_sensor_frame(11, 0, kValue), s), FrameVerdict::out_of_order);
}

TEST(SensorFrame, SequenceWrapIsNotMistakenForReordering) {
  FrameReceiver rx;
  SensorSample s;
  ASSERT_EQ(rx.receive(encode_sensor_frame(0xFFFFFFFFu, 0, kValue), s), FrameVerdict::accepted);
  EXPECT_EQ(rx.receive(encode_sensor_frame(0u, 0, kValue), s), FrameVerdict::accepted);
  EXPECT_EQ(rx.receive(encode_sensor_frame(0xFFFFFFFFu, 0, kValue), s), FrameVerdict::out_of_order);
}


// A sender session: frames 0, 1, 2, … sampled every period from `first_stamp`.
struct Sender {
  Tick stamp;
  std::uint32_t seq = 0;
  explicit Sender(Tick first_stamp) : stamp(first_stamp) {}
  SensorFrameBytes next() {
    const SensorFrameBytes f = encode_sensor_frame(seq++, stamp, kValue);
    stamp += 20000;
    return f;
  }
};

// Sends `n` frames of `tx` to `rx`; returns the indices (from 0) of the accepted ones.
std::vector<int> accepted_of(FrameReceiver& rx, Sender& tx, int n, std::vector<SensorFrameBytes>* sent = nullptr) {
  std::vector<int> accepted;
  for (int i = 0; i < n; ++i) {
    const SensorFrameBytes f = tx.next();
    if (sent) sent->push_back(f);
    SensorSample s;
    if (rx.receive(f, s) == FrameVerdict::accepted) accepted.push_back(i);
  }
  return accepted;
}

TEST(SensorFrame, SenderRestartIsResynchronisedWithinTheBound) {
  FrameReceiver rx;
  Sender first(0xFFF00000u);  // stamps cross the tick counter's wrap
  ASSERT_EQ(accepted_of(rx, first, 100000).size(), 100000u);
  Sender restarted(first.stamp);  // sequence back to 0, time goes on
  const std::vector<int> accepted = accepted_of(rx, restarted, 1000);
  ASSERT_FALSE(accepted.empty()) << "no frame accepted after the restart";
  EXPECT_EQ(accepted.front(), kResyncFrames - 1);
  EXPECT_EQ(accepted.size(), static_cast<std::size_t>(1000 - (kResyncFrames - 1)));
}

TEST(SensorFrame, RestartOverALossyLinkCountsReceivedFrames) {
  FrameReceiver rx;
  Sender first(0);
  accepted_of(rx, first, 500);
  Sender restarted(first.stamp);
  SensorSample s;
  int received = 0;
  for (int i = 0; i < 40; ++i) {
    const SensorFrameBytes f = restarted.next();
    if (i % 3 == 1) continue;  // lost
    ++received;
    const FrameVerdict v = rx.receive(f, s);
    EXPECT_EQ(v == FrameVerdict::accepted, received >= kResyncFrames) << "frame " << i;
  }
}

TEST(SensorFrame, ReplayedFramesAreRefusedBeforeAndAfterARestart) {
  FrameReceiver rx;
  Sender first(1000);
  std::vector<SensorFrameBytes> old_session;
  accepted_of(rx, first, 2000, &old_session);
  SensorSample s;
  // The whole session again, in order: every frame refused, no resync.
  for (const auto& f : old_session) EXPECT_NE(rx.receive(f, s), FrameVerdict::accepted);
  // A restart, then the old session's frames once more: their sequence
  // numbers are now "newer", but they were stamped before the new session.
  Sender restarted(first.stamp);
  std::vector<SensorFrameBytes> new_session;
  ASSERT_FALSE(accepted_of(rx, restarted, 50, &new_session).empty());
  for (const auto& f : old_session) EXPECT_NE(rx.receive(f, s), FrameVerdict::accepted);
  for (const auto& f : new_session) EXPECT_NE(rx.receive(f, s), FrameVerdict::accepted);
  // and the live sender is still heard.
  EXPECT_EQ(accepted_of(rx, restarted, 10).size(), 10u);
}

}  // namespace
}  // namespace imbrt
