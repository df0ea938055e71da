// A host-in-the-loop episode with the real firmware (fw_link_loop) under
// qemu-system-arm: the plant here, the control step on the emulated MCU,
// the link protocol over its UART0. IMBRT_HIL_FIRMWARE and IMBRT_HIL_MACHINE
// name the firmware and the board (set by tests/hil/CMakeLists.txt).
#include <gtest/gtest.h>

#include <cstdlib>
#include <iostream>

#include "core/models/cartpole.hpp"
#include "targets/hil/hil_episode.hpp"
#include "targets/hil/qemu_link.hpp"

namespace {

std::string env(const char* name) {
  const char* v = std::getenv(name);
  return v ? v : "";
}

TEST(HilQemu, CleanLinkEpisodeSurvivesWithCleanCounters) {
  const std::string firmware = env("IMBRT_HIL_FIRMWARE");
  const std::string machine = env("IMBRT_HIL_MACHINE");
  ASSERT_FALSE(firmware.empty() || machine.empty()) << "set IMBRT_HIL_FIRMWARE and IMBRT_HIL_MACHINE";
  imb::hil::QemuOptions q;
  q.machine = machine;
  q.cpu = imb::hil::cpu_for_machine(machine);
  q.firmware = firmware;
  imb::hil::QemuLink link(q);

  imb::hil::HilOptions o;
  o.steps = 300;
  o.seed = 11;
  const imb::hil::HilResult r = imb::hil::run_hil_episode(link, o);
  ASSERT_TRUE(r.error.empty()) << r.error << " (QEMU status " << link.exit_status() << ")";
  std::cout << machine << ": steps=" << r.steps << " worst_theta=" << r.worst_theta << " worst_x=" << r.worst_x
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

}  // namespace
