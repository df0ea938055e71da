// A host-in-the-loop episode with the real firmware (fw_link_loop) under
// qemu-system-arm: the plant here, the control step on the emulated MCU,
// the link protocol over its UART0. IMBRT_HIL_FIRMWARE and IMBRT_HIL_MACHINE
// name the firmware and the board (set by tests/hil/CMakeLists.txt).
#include <gtest/gtest.h>

#include <cstdlib>
#include <iostream>

#include "core/plants/cartpole/profile.hpp"
#include "sim/cartpole.hpp"
#include "targets/hil/hil_episode.hpp"
#include "targets/hil/qemu_link.hpp"
#include "tests/hil/qemu_test_util.hpp"

namespace {

using hil_test::env;
using hil_test::qemu_options;

TEST(HilQemu, CleanLinkEpisodeSurvivesWithCleanCounters) {
  ASSERT_FALSE(env("IMBRT_HIL_FIRMWARE").empty() || env("IMBRT_HIL_MACHINE").empty())
      << "set IMBRT_HIL_FIRMWARE and IMBRT_HIL_MACHINE";
  const std::string machine = env("IMBRT_HIL_MACHINE");
  imb::hil::QemuLink link(qemu_options());

  imb::hil::HilOptions o;
  o.steps = 300;
  o.seed = 11;
  const imb::hil::HilResult r = imb::hil::run_hil_episode<imbrt::cartpole::Profile, imb::plant::CartPole>(link, o);
  ASSERT_TRUE(r.error.empty()) << r.error << " (QEMU status " << link.exit_status() << ")";
  std::cout << machine << ": steps=" << r.steps << " worst_theta=" << r.worst.at(0) << " worst_x=" << r.worst.at(1)
            << " host_frames=" << r.host.frames_accepted << " device_frames=" << r.device.frames_accepted << "\n";
  EXPECT_TRUE(r.survived) << "fell at step " << r.steps;
  EXPECT_EQ(r.commands_applied, 300);
  EXPECT_EQ(r.commands_missing, 0);
  EXPECT_EQ(r.nonfinite_commands, 0);
  // A clean link: nothing dropped on either side, every frame accepted.
  EXPECT_EQ(r.host.dropped_total(), 0u);
  EXPECT_TRUE(r.announced);
  // The boot announcement, the HELLO answer, then command + telemetry + heartbeat a period.
  EXPECT_EQ(r.host.frames_accepted, 2u + 3u * 300u);
  EXPECT_EQ(r.device.steps, 300u);
  for (std::size_t i = 0; i < r.device.frames_dropped.size(); ++i)
    EXPECT_EQ(r.device.frames_dropped[i], 0u) << to_string(static_cast<imbrt::link::DropReason>(i + 1));
  // The last telemetry was sent while serving the last heartbeat: HELLO, a
  // sample and a heartbeat a period, and the ACK of every command but the last.
  EXPECT_EQ(r.device.frames_accepted, 1u + 2u * 300u + 299u);
  // The firmware reports what it was compiled for.
  const bool fixed = machine == "mps2-an385";
  EXPECT_EQ(r.device_hello.number_type, fixed ? 1 : 0);
  EXPECT_EQ(r.device_hello.networks[0], imbrt::link::shape_of<imbrt::CartpoleActor<float>>(1));
  EXPECT_EQ(r.device_hello.networks[1], imbrt::link::shape_of<imbrt::CartpoleVe<float>>(2));
  EXPECT_EQ(r.device_hello.networks[2], imbrt::link::shape_of<imbrt::CartpoleFallback<float>>(3));
  EXPECT_STREQ(r.device_hello.plant_id.data(), "cartpole");
}

TEST(HilQemu, MissingFirmwareIsNamed) {
  imb::hil::QemuOptions q = qemu_options();
  q.firmware = "/nonexistent/fw.elf";
  try {
    imb::hil::QemuLink link(q);
    FAIL() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/fw.elf"), std::string::npos) << e.what();
  }
}

TEST(HilQemu, MissingQemuIsNamed) {
  imb::hil::QemuOptions q = qemu_options();
  q.qemu = "/nonexistent/qemu-system-arm";
  try {
    imb::hil::QemuLink link(q);
    FAIL() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("cannot start /nonexistent/qemu-system-arm"), std::string::npos) << e.what();
  }
}

// QEMU that gives up (a CPU the board does not have) ends the episode with an
// error at once instead of hanging it.
TEST(HilQemu, QemuThatExitsEndsTheEpisodeWithAnError) {
  imb::hil::QemuOptions q = qemu_options();
  q.cpu = "cortex-a9";
  imb::hil::HilResult r;
  try {
    imb::hil::QemuLink link(q);
    r = imb::hil::run_hil_episode<imbrt::cartpole::Profile, imb::plant::CartPole>(link, imb::hil::HilOptions{});
  } catch (const std::runtime_error& e) {
    r.error = e.what();
  }
  EXPECT_FALSE(r.error.empty());
  EXPECT_FALSE(r.survived);
}

// The goal scenario, on a short episode: 10 % frame loss in both
// directions and a 0.5 s sensor blackout every 4 s (one in 300 steps).
TEST(HilQemu, LossBothWaysAndBlackoutSurvive) {
  imb::hil::QemuLink link(qemu_options());
  imb::hil::HilOptions o;
  o.steps = 300;
  o.seed = 12;
  o.scenario.link.loss_probability = 0.10;
  o.scenario.sensor.blackout = {100, 25, 200};
  o.uplink.loss_probability = 0.10;
  const imb::hil::HilResult r = imb::hil::run_hil_episode<imbrt::cartpole::Profile, imb::plant::CartPole>(link, o);
  ASSERT_TRUE(r.error.empty()) << r.error;
  std::cout << env("IMBRT_HIL_MACHINE") << ": steps=" << r.steps << " worst_theta=" << r.worst.at(0)
            << " samples_sent=" << r.samples_sent << " downlink_faulted=" << r.downlink_faulted
            << " uplink_faulted=" << r.uplink_faulted << " commands_missing=" << r.commands_missing
            << " fallback_activations=" << r.device.fallback_activations << "\n";
  EXPECT_TRUE(r.survived) << "fell at step " << r.steps;
  EXPECT_GT(r.downlink_faulted, 0);
  EXPECT_GT(r.uplink_faulted, 0);
  EXPECT_EQ(r.commands_missing, r.uplink_faulted);  // loss only: each faulted command is a missing one
  EXPECT_EQ(r.samples_sent, 300 - 25);
  // Lost frames never reach a decoder: nothing is dropped, on either side.
  EXPECT_EQ(r.host.dropped_total(), 0u);
  std::uint32_t device_drops = 0;
  for (std::uint32_t d : r.device.frames_dropped) device_drops += d;
  EXPECT_EQ(device_drops, 0u);
  EXPECT_EQ(r.device.steps, 300u);
}

}  // namespace
