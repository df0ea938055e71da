// The in-process target's sensor port: the firmware's link receiver behind a
// HAL sensor port. Samples arrive with their stamp and value; a corrupted
// frame is counted bad and dropped at every bit, in the period it arrived; duplicates, reordering and a
// restarted sender's old session are counted out of order and dropped.
#include <gtest/gtest.h>

#include "core/link/link_sender.hpp"
#include "core/plants/cartpole/runtime.hpp"
#include "core/link/messages.hpp"
#include "targets/fault_host/host_ports.hpp"
#include "targets/fault_host/wire_frame.hpp"

namespace imb::fault {
namespace {

using Cart = imbrt::cartpole::Profile;
const imbrt::cartpole::StateVector kValue{0.5f, -1.25f, 0.0625f, 3.0f};

struct Sensor {
  imbrt::link::LinkSender tx;
  explicit Sensor(std::uint32_t session) { tx.start(session); }
  WireFrame hello() { return encode_wire_frame(tx, imbrt::link::HelloMsg{}); }
  WireFrame sample(std::uint32_t stamp) {
    imbrt::link::SensorSampleMsg m;
    m.stamp = stamp;
    m.value = wire_sample<Cart>(kValue);
    return encode_wire_frame(tx, m);
  }
};

imbrt::cartpole::SensorSample read_one(LinkSensorPort<Cart>& port, std::vector<WireFrame> frames) {
  port.deliver(std::move(frames));
  imbrt::cartpole::SensorSample s;
  port.read(s);
  return s;
}

TEST(LinkSensorPort, DeliversTheSampleWithItsStampAndValue) {
  LinkSensorPort<Cart> port;
  Sensor sensor(kSensorSession);
  ASSERT_TRUE(port.connect(sensor.hello()));
  const imbrt::cartpole::SensorSample s = read_one(port, {sensor.sample(123456)});
  ASSERT_TRUE(s.present);
  EXPECT_EQ(s.stamp, 123456u);
  EXPECT_EQ(s.value, kValue);
  EXPECT_EQ(port.frames_bad(), 0);
  EXPECT_EQ(port.frames_out_of_order(), 0);
}

TEST(LinkSensorPort, NoSampleBeforeTheSessionIsOpened) {
  LinkSensorPort<Cart> port;
  Sensor sensor(kSensorSession);
  const imbrt::cartpole::SensorSample s = read_one(port, {sensor.sample(1)});
  EXPECT_FALSE(s.present);
  EXPECT_EQ(port.frames_out_of_order(), 1);
}

TEST(LinkSensorPort, EverySingleBitFlipIsDroppedAndCountedBad) {
  LinkSensorPort<Cart> port;
  Sensor sensor(kSensorSession);
  ASSERT_TRUE(port.connect(sensor.hello()));
  std::uint32_t stamp = 10;
  const WireFrame good = sensor.sample(stamp);
  for (std::size_t bit = 0; bit < good.size() * 8; ++bit) {  // the delimiters too
    WireFrame f = sensor.sample(++stamp);
    f[bit / 8] ^= static_cast<std::byte>(1u << (bit % 8));
    const imbrt::cartpole::SensorSample s = read_one(port, {f});
    EXPECT_FALSE(s.present) << bit;
    // A corrupted opening delimiter merges the frame with the idle line
    // before it; any other flip cuts, garbles or fails the CRC. Either way
    // the damage is counted in the period it arrived.
    EXPECT_GE(port.frames_bad(), 1) << bit;
    EXPECT_EQ(port.frames_out_of_order(), 0) << bit;
  }
  EXPECT_TRUE(read_one(port, {sensor.sample(++stamp)}).present);  // the receiver is in sync again
}

TEST(LinkSensorPort, DuplicatesAndOlderFramesAreDroppedAsOutOfOrder) {
  LinkSensorPort<Cart> port;
  Sensor sensor(kSensorSession);
  ASSERT_TRUE(port.connect(sensor.hello()));
  const WireFrame a = sensor.sample(1), b = sensor.sample(2);
  imbrt::cartpole::SensorSample s = read_one(port, {b, a, b});  // b newer, then a late, then b again
  ASSERT_TRUE(s.present);
  EXPECT_EQ(s.stamp, 2u);
  EXPECT_EQ(port.frames_out_of_order(), 2);
  EXPECT_EQ(port.frames_bad(), 0);
}

TEST(LinkSensorPort, ARestartedSenderIsAcceptedAtOnceAndItsOldSessionNeverAgain) {
  LinkSensorPort<Cart> port;
  Sensor old_sensor(kSensorSession);
  ASSERT_TRUE(port.connect(old_sensor.hello()));
  std::vector<WireFrame> old_frames;
  for (std::uint32_t k = 0; k < 5; ++k) old_frames.push_back(old_sensor.sample(100 + k));
  for (const WireFrame& f : old_frames) ASSERT_TRUE(read_one(port, {f}).present);

  Sensor restarted(kSensorSession + 1);  // numbers its frames from 0 again, in another session
  ASSERT_TRUE(port.connect(restarted.hello()));
  const imbrt::cartpole::SensorSample s = read_one(port, {restarted.sample(200)});
  ASSERT_TRUE(s.present);
  EXPECT_EQ(s.stamp, 200u);
  const imbrt::cartpole::SensorSample replay = read_one(port, old_frames);  // the old session, replayed
  EXPECT_FALSE(replay.present);
  EXPECT_EQ(port.frames_out_of_order(), static_cast<int>(old_frames.size()));
}

}  // namespace
}  // namespace imb::fault
