// Sessions: the handshake, and resynchronisation after a restart of either
// side: no frame of an earlier session is accepted afterwards, and the new
// session's frames are, from the first one.
#include <gtest/gtest.h>

#include <memory>

#include "tests/link/link_test_util.hpp"

namespace {

using namespace link_test;

// Both ends of one link, host and device, each with its sender and receiver.
struct Ends {
  LinkSender host_tx, device_tx;
  std::unique_ptr<LinkReceiver> host_rx = std::make_unique<LinkReceiver>(Role::host);
  std::unique_ptr<LinkReceiver> device_rx = std::make_unique<LinkReceiver>(Role::device);

  // The host opens a session; the device adopts it and answers.
  void open(std::uint32_t nonce) {
    host_rx->open_session(nonce);
    host_tx.start(nonce);
    const Fed f = feed(*device_rx, encoded(host_tx, host_hello()));
    ASSERT_EQ(f.events, std::vector<LinkEvent>{LinkEvent::session_opened});
    device_tx.start(device_rx->session());
    const Fed g = feed(*host_rx, encoded(device_tx, device_hello()));
    ASSERT_EQ(g.accepted, std::vector<MsgType>{MsgType::hello});
  }
  void restart_device() {
    device_rx = std::make_unique<LinkReceiver>(Role::device);
    device_tx.start(0);
  }
  void restart_host() {
    host_rx = std::make_unique<LinkReceiver>(Role::host);
    host_tx = LinkSender{};
  }
};

TEST(LinkSession, HandshakeThenTrafficBothWays) {
  Ends e;
  e.open(11);
  EXPECT_EQ(feed(*e.device_rx, encoded(e.host_tx, SensorSampleMsg{})).accepted.size(), 1u);
  EXPECT_EQ(feed(*e.host_rx, encoded(e.device_tx, ActuatorCommandMsg{})).accepted.size(), 1u);
}

TEST(LinkSession, DeviceRestart) {
  Ends e;
  e.open(11);
  const Bytes old_command = encoded(e.device_tx, ActuatorCommandMsg{});
  EXPECT_EQ(feed(*e.host_rx, old_command).accepted.size(), 1u);

  e.restart_device();
  // The rebooted device drops the host's traffic until a new session opens.
  EXPECT_EQ(feed(*e.device_rx, encoded(e.host_tx, SensorSampleMsg{})).drops,
            std::vector<DropReason>{DropReason::no_session});
  // Its announcement tells the host to open one.
  EXPECT_EQ(feed(*e.host_rx, encoded(e.device_tx, device_hello())).events,
            std::vector<LinkEvent>{LinkEvent::announced});
  e.open(12);
  // A late duplicate of the old session's command is refused, though its sequence looks new.
  EXPECT_EQ(feed(*e.host_rx, old_command).drops, std::vector<DropReason>{DropReason::wrong_session});
  EXPECT_EQ(feed(*e.host_rx, encoded(e.device_tx, ActuatorCommandMsg{})).accepted.size(), 1u);
}

TEST(LinkSession, HostRestart) {
  Ends e;
  e.open(11);
  std::vector<Bytes> old_samples;
  for (int i = 0; i < 5; ++i) old_samples.push_back(encoded(e.host_tx, SensorSampleMsg{}));
  EXPECT_EQ(feed(*e.device_rx, old_samples[0]).accepted.size(), 1u);

  e.restart_host();
  e.open(99);  // the new host's nonce; its sequence restarts at 0
  EXPECT_EQ(feed(*e.device_rx, encoded(e.host_tx, SensorSampleMsg{})).accepted.size(), 1u);
  // The old session's frames still in flight: refused, though newer by sequence than the new session's.
  for (std::size_t i = 1; i < old_samples.size(); ++i)
    EXPECT_EQ(feed(*e.device_rx, old_samples[i]).drops, std::vector<DropReason>{DropReason::wrong_session});
  // A new host's HELLO cut short by a restart merges with nothing: the leading delimiter closes it.
  const Bytes hello = encoded(e.host_tx, host_hello());
  const Fed f = feed(*e.device_rx, concat({Bytes(hello.begin(), hello.begin() + 20), encoded(e.host_tx, SensorSampleMsg{})}));
  EXPECT_EQ(f.drops.size(), 1u);
  EXPECT_EQ(f.accepted.size(), 1u);
}

TEST(LinkSession, DuplicateHelloDoesNotReopenAndStaleHelloIsRefused) {
  Ends e;
  e.open(11);
  const Bytes hello11 = encoded(e.host_tx, host_hello());  // a retransmission: newer sequence, same session
  EXPECT_EQ(feed(*e.device_rx, hello11).events, std::vector<LinkEvent>{LinkEvent::frame});
  EXPECT_EQ(feed(*e.device_rx, hello11).drops, std::vector<DropReason>{DropReason::replayed});
  e.open(12);
  // A late HELLO of session 11 must not drag the device back.
  EXPECT_EQ(feed(*e.device_rx, hello11).drops, std::vector<DropReason>{DropReason::stale_session});
  EXPECT_EQ(e.device_rx->session(), 12u);
}

TEST(LinkSession, HostHelloWithSessionZeroIsRefused) {
  Ends e;
  LinkSender bad;
  bad.start(0);
  EXPECT_EQ(feed(*e.device_rx, encoded(bad, host_hello())).drops, std::vector<DropReason>{DropReason::wrong_session});
}

TEST(LinkSession, HostWithoutSessionDropsEverythingButAnnouncements) {
  LinkReceiver host(Role::host);
  LinkSender dev;
  dev.start(5);
  EXPECT_EQ(feed(host, encoded(dev, ActuatorCommandMsg{})).drops, std::vector<DropReason>{DropReason::no_session});
  dev.start(0);
  EXPECT_EQ(feed(host, encoded(dev, device_hello())).events, std::vector<LinkEvent>{LinkEvent::announced});
}

}  // namespace
