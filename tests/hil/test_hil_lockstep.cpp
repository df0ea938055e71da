// The host end (targets/hil/hil_episode.hpp) against the device end
// (targets/mps2/link_device.hpp) in one process, over byte queues: the
// lockstep protocol without QEMU. On a clean link the episode is the
// in-process campaign's nominal episode, step for step.
#include <gtest/gtest.h>

#include <deque>
#include <functional>

#include "core/link/messages.hpp"
#include "targets/fault_host/episode.hpp"
#include "sim/cartpole.hpp"
#include "targets/hil/hil_episode.hpp"
#include "targets/mps2/link_device.hpp"
#include "tests/hil/hil_test_util.hpp"

namespace {

using hil_test::Queue;
using Step = imbrt::CartpoleControlStep<float>;

using DeviceEnd = hil_test::QueueLink;

// The host's link: waiting for bytes runs the device on what the host sent.
struct HostEnd {
  Queue& in;
  Queue& out;
  imbrt::link::LinkDevice<imbrt::cartpole::Profile, DeviceEnd, Step>* device = nullptr;
  std::size_t reboot_after_bytes = 0;  // > 0: the device restarts once, after this many bytes
  std::function<void()> reboot{};
  std::size_t served = 0;

  bool read(std::byte& b) { return DeviceEnd{in, out}.read(b); }
  bool write(std::span<const std::byte> bytes) { return DeviceEnd{in, out}.write(bytes); }
  bool wait_readable(int) {
    while (in.empty() && !out.empty()) {
      device->poll();
      if (reboot_after_bytes != 0 && ++served == reboot_after_bytes) reboot();
    }
    return !in.empty();
  }
};

class Lockstep : public ::testing::Test {
 protected:
  void SetUp() override {
    nets = hil_test::load_trained();
    ASSERT_NE(nets, nullptr) << hil_test::kTrainedBlob;
    cfg = hil_test::firmware_config(nets->metadata);
    step = std::make_unique<Step>(nets->actor, nets->ve, nets->fallback, cfg);
    boot();
  }
  void boot() {
    device = std::make_unique<imbrt::link::LinkDevice<imbrt::cartpole::Profile, DeviceEnd, Step>>(
        device_end, *step,
        imbrt::link::device_hello<imbrt::CartpoleActor<float>, imbrt::CartpoleVe<float>, imbrt::CartpoleFallback<float>>(
            0, nets->metadata, 1));
    device->announce();
    host_end.device = device.get();
  }

  Queue to_device, to_host;
  DeviceEnd device_end{to_device, to_host};
  HostEnd host_end{to_host, to_device, nullptr, 0, {}, 0};
  std::unique_ptr<imbrt::CartpoleNetworks<float>> nets;
  imbrt::cartpole::ControlConfig cfg;
  std::unique_ptr<Step> step;
  std::unique_ptr<imbrt::link::LinkDevice<imbrt::cartpole::Profile, DeviceEnd, Step>> device;
};

TEST_F(Lockstep, CleanLinkEpisodeEqualsTheInProcessOne) {
  imb::hil::HilOptions o;
  o.steps = 300;
  o.seed = 11;
  const imb::hil::HilResult r = imb::hil::run_hil_episode<imbrt::cartpole::Profile, imb::plant::CartPole>(host_end, o);
  ASSERT_TRUE(r.error.empty()) << r.error;
  EXPECT_TRUE(r.announced);
  EXPECT_TRUE(r.survived) << "fell at step " << r.steps;
  EXPECT_EQ(r.commands_applied, 300);
  EXPECT_EQ(r.commands_missing, 0);
  EXPECT_EQ(r.host.dropped_total(), 0u);
  EXPECT_EQ(r.device.steps, 300u);
  for (std::uint32_t d : r.device.frames_dropped) EXPECT_EQ(d, 0u);
  EXPECT_EQ(r.device_hello.networks[0], imbrt::link::shape_of<imbrt::CartpoleActor<float>>(1));
  EXPECT_STREQ(r.device_hello.plant_id.data(), "cartpole");

  imb::fault::EpisodeOptions eo;
  eo.seed = 11;
  eo.steps = 300;
  const imb::fault::EpisodeResult in_process = imb::fault::run_episode<imb::plant::CartPole>(*nets, cfg, imb::fault::Scenario{}, eo);
  EXPECT_EQ(in_process.steps, r.steps);
  EXPECT_EQ(in_process.worst, r.worst);  // bit for bit: same samples, ticks and commands
}

// Sensor, downlink and actuator faults are drawn from the in-process
// campaign's seeds, every corrupted, duplicated or overtaken frame is dropped
// on both paths, and the device learns of a lost command from the missing
// ACK before its next step, as the in-process step does from its actuator
// port: so the episodes agree bit for bit there too. (Not under `combined`:
// there a sample held back one period while the next one is lost arrives
// alone; in-process it is newer than the last accepted sample and taken,
// here the period's HEARTBEAT, newer by sequence, came before it and it is
// dropped as replayed. One sequence space per sender, docs/link-protocol.md.)
TEST_F(Lockstep, FaultyDownlinkEpisodesEqualTheInProcessOnes) {
  for (const char* name : {"packet_loss_20", "gilbert_elliott", "duplicate_reorder", "bit_flips", "blackout_025",
                           "sensor_loss_20", "noise", "stuck", "actuator_loss"}) {
    SCOPED_TRACE(name);
    const imb::fault::Scenario s = imb::fault::load_scenario(std::string(IMBRT_SCENARIO_DIR) + "/" + name + ".toml",
                                                                   imb::fault::channel_names_of<imbrt::cartpole::Profile>());
    to_device.clear();
    to_host.clear();
    boot();
    imb::hil::HilOptions o;
    o.steps = 500;
    o.seed = 21;
    o.scenario = s;
    const imb::hil::HilResult r = imb::hil::run_hil_episode<imbrt::cartpole::Profile, imb::plant::CartPole>(host_end, o);
    ASSERT_TRUE(r.error.empty()) << r.error;
    imb::fault::EpisodeOptions eo;
    eo.seed = 21;
    eo.steps = 500;
    const imb::fault::EpisodeResult in_process = imb::fault::run_episode<imb::plant::CartPole>(*nets, cfg, s, eo);
    EXPECT_EQ(in_process.steps, r.steps);
    EXPECT_EQ(in_process.survived, r.survived);
    EXPECT_EQ(in_process.worst, r.worst);
    EXPECT_EQ(r.uplink_faulted, 0);
    // Every faulted sample frame is accounted for: lost, or dropped by a reason.
    const imbrt::link::LinkCounters& c = device->counters();
    EXPECT_EQ(c.frames_seen, c.frames_accepted + c.dropped_total());
    if (s.link.bit_flip_probability > 0) {
      EXPECT_GT(c.dropped_total(), 0u);
    }
    if (s.link.duplicate_probability > 0) {
      EXPECT_GT(c.dropped_by(imbrt::link::DropReason::replayed), 0u);
    }
  }
}

TEST_F(Lockstep, CombinedFaultsSurviveAsInProcess) {
  const imb::fault::Scenario s = imb::fault::load_scenario(std::string(IMBRT_SCENARIO_DIR) + "/combined.toml",
                                                           imb::fault::channel_names_of<imbrt::cartpole::Profile>());
  for (std::uint64_t seed : {21u, 22u, 23u}) {
    to_device.clear();
    to_host.clear();
    boot();
    imb::hil::HilOptions o;
    o.steps = 1000;
    o.seed = seed;
    o.scenario = s;
    const imb::hil::HilResult r = imb::hil::run_hil_episode<imbrt::cartpole::Profile, imb::plant::CartPole>(host_end, o);
    ASSERT_TRUE(r.error.empty()) << r.error;
    imb::fault::EpisodeOptions eo;
    eo.seed = seed;
    eo.steps = 1000;
    EXPECT_EQ(imb::fault::run_episode<imb::plant::CartPole>(*nets, cfg, s, eo).survived, r.survived) << seed;
  }
}

TEST_F(Lockstep, UplinkFaultsHoldTheLastCommand) {
  imb::hil::HilOptions o;
  o.steps = 300;
  o.uplink.loss_probability = 0.10;
  o.uplink.duplicate_probability = 0.05;
  o.uplink.reorder_probability = 0.05;
  o.uplink.bit_flip_probability = 0.05;
  const imb::hil::HilResult r = imb::hil::run_hil_episode<imbrt::cartpole::Profile, imb::plant::CartPole>(host_end, o);
  ASSERT_TRUE(r.error.empty()) << r.error;
  EXPECT_GT(r.uplink_faulted, 0);
  EXPECT_GT(r.commands_missing, 0);
  EXPECT_EQ(r.commands_applied + r.commands_missing, r.steps);
  EXPECT_GT(r.host.dropped_by(imbrt::link::DropReason::replayed), 0u);  // duplicates and overtaken commands
  EXPECT_EQ(r.host.frames_seen, r.host.frames_accepted + r.host.dropped_total());
  // The same seed and faults give the same episode.
  to_device.clear();
  to_host.clear();
  step = std::make_unique<Step>(nets->actor, nets->ve, nets->fallback, cfg);
  boot();
  const imb::hil::HilResult again = imb::hil::run_hil_episode<imbrt::cartpole::Profile, imb::plant::CartPole>(host_end, o);
  EXPECT_EQ(again.steps, r.steps);
  EXPECT_EQ(again.worst, r.worst);
  EXPECT_EQ(again.commands_missing, r.commands_missing);
}

// A host that restarts (a new process, a new nonce) finds the device
// running: the device adopts the new session, starts a fresh run, and the
// new episode is a fresh in-process episode, bit for bit; the old session's
// frames still in flight are refused.
TEST_F(Lockstep, HostRestartOpensAFreshRunOnTheRunningDevice) {
  imb::hil::HilOptions first;
  first.steps = 120;
  first.seed = 5;
  first.session_nonce = 0xAAAA0001u;
  ASSERT_TRUE((imb::hil::run_hil_episode<imbrt::cartpole::Profile, imb::plant::CartPole>(host_end, first).error.empty()));
  // A frame of the old session, sent just before the host died, arrives late.
  imbrt::link::LinkSender old_host;
  old_host.start(first.session_nonce);
  imbrt::link::EncodedFrame scratch;
  for (int i = 0; i < 1000; ++i) old_host.encode(imbrt::link::MsgType::heartbeat, {}, scratch);  // its sequence is far ahead
  const imbrt::link::SensorSampleMsg late{};
  imbrt::link::EncodedFrame late_frame;
  const std::size_t n = imbrt::link::encode_message(old_host, late, late_frame);

  imb::hil::HilOptions second;
  second.steps = 300;
  second.seed = 11;
  second.session_nonce = 0xBBBB0002u;
  const imb::hil::HilResult r = imb::hil::run_hil_episode<imbrt::cartpole::Profile, imb::plant::CartPole>(host_end, second);
  ASSERT_TRUE(r.error.empty()) << r.error;
  EXPECT_FALSE(r.announced);  // the device did not restart
  const std::uint32_t wrong_before = device->counters().dropped_by(imbrt::link::DropReason::wrong_session);
  to_device.insert(to_device.end(), late_frame.begin(), late_frame.begin() + static_cast<std::ptrdiff_t>(n));
  while (!to_device.empty()) device->poll();
  EXPECT_EQ(device->counters().dropped_by(imbrt::link::DropReason::wrong_session), wrong_before + 1);

  imb::fault::EpisodeOptions eo;
  eo.seed = 11;
  eo.steps = 300;
  const imb::fault::EpisodeResult in_process = imb::fault::run_episode<imb::plant::CartPole>(*nets, cfg, imb::fault::Scenario{}, eo);
  EXPECT_EQ(in_process.steps, r.steps);
  EXPECT_EQ(in_process.worst, r.worst);
  EXPECT_EQ(r.device.steps, 300u);  // the health record restarted with the run
}

TEST_F(Lockstep, DeviceRestartMidEpisodeIsReported) {
  host_end.reboot_after_bytes = 4000;
  host_end.reboot = [&] {
    to_device.clear();
    boot();
  };
  imb::hil::HilOptions o;
  o.steps = 300;
  const imb::hil::HilResult r = imb::hil::run_hil_episode<imbrt::cartpole::Profile, imb::plant::CartPole>(host_end, o);
  EXPECT_EQ(r.error, "the device restarted mid-episode");
  EXPECT_TRUE(r.announced);
  EXPECT_LT(r.steps, 300);
}

}  // namespace
