// Sensor frames: round trip, every single-bit flip caught by the CRC,
// duplicates and reordering caught by the sequence number (across its wrap).
#include <gtest/gtest.h>

#include "core/control/frame.hpp"

namespace imbrt {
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

}  // namespace
}  // namespace imbrt
