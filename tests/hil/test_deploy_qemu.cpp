// Deploys to the real firmware (fw_link_loop) under qemu-system-arm, in the
// middle of a host-in-the-loop episode: a good blob switches between two
// periods with none missed and its actor then controls; refused blobs leave
// the built-in one controlling; QEMU killed mid-transfer and started again
// boots a controlling target. QEMU's memory does not outlive its process,
// so the restart boots with blank slots (the built-in blob); power loss with
// the slots' memory kept is tests/hil/test_deploy.cpp. IMBRT_HIL_FIRMWARE,
// IMBRT_HIL_MACHINE and IMBRT_HIL_BLOB (the firmware's built-in blob) are set
// by tests/hil/CMakeLists.txt.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <iostream>
#include <memory>

#include "targets/hil/deploy_host.hpp"
#include "targets/hil/hil_episode.hpp"
#include "targets/hil/qemu_link.hpp"
#include "tests/hil/qemu_test_util.hpp"
#include "tests/hil/deploy_test_util.hpp"

namespace {

using imbrt::link::NackReason;
using namespace deploy_test;

using hil_test::env;
using hil_test::qemu_options;

template <class Fn>
imb::hil::HilResult episode(imb::hil::QemuLink& link, int steps, int at, Fn fn) {
  imb::hil::HilOptions o;
  o.steps = steps;
  o.seed = 11;
  o.between_periods = [&](int k, imbrt::link::LinkSender& tx, imbrt::link::LinkReceiver& rx) -> std::string {
    if (k != at) return {};
    imb::hil::DeploySender<imb::hil::QemuLink> sender(link, tx, rx);
    fn(sender);
    return {};
  };
  return imb::hil::run_hil_episode(link, o);
}

class DeployQemu : public ::testing::Test {
 protected:
  void SetUp() override {
    ASSERT_FALSE(env("IMBRT_HIL_FIRMWARE").empty() || env("IMBRT_HIL_BLOB").empty()) << "set IMBRT_HIL_*";
    builtin = read_bytes(env("IMBRT_HIL_BLOB"));
    ASSERT_FALSE(builtin.empty()) << env("IMBRT_HIL_BLOB");
    imb::hil::QemuLink link(qemu_options());
    plain = episode(link, 300, -1, [](auto&) {});
    ASSERT_TRUE(plain.error.empty()) << plain.error;
  }
  Bytes builtin;
  imb::hil::HilResult plain;
};

TEST_F(DeployQemu, GoodBlobSwitchesMidEpisodeWithNoPeriodMissed) {
  const Bytes good = with_actor_bias_moved(builtin, 0.05f);
  imb::hil::QemuLink link(qemu_options());
  imb::hil::DeployOutcome out;
  const imb::hil::HilResult r = episode(link, 300, 150, [&](auto& s) { out = s.deploy(good); });
  ASSERT_TRUE(r.error.empty()) << r.error;
  ASSERT_TRUE(out.ok) << imbrt::link::to_string(out.reason) << " " << out.error;
  std::cout << env("IMBRT_HIL_MACHINE") << ": deployed " << good.size() << " bytes in " << out.frames << " frames, "
            << out.wire_bytes << " bytes down, " << out.retries << " retries\n";
  EXPECT_EQ(out.running_blob, blob_id(good));
  EXPECT_TRUE(r.survived);
  EXPECT_EQ(r.commands_missing, 0);
  EXPECT_EQ(r.device.steps, 300u);  // one control step per heartbeat, none missed
  for (int k = 0; k < 150; ++k) ASSERT_EQ(plain.commands[k], r.commands[k]) << k;
  EXPECT_NE(plain.commands[150], r.commands[150]);  // the new actor is in control from the next period
}

TEST_F(DeployQemu, RefusedBlobsLeaveTheRunningOneControlling) {
  imb::hil::QemuLink link(qemu_options());
  imb::hil::DeployOutcome plant, shape;
  const imb::hil::HilResult r = episode(link, 300, 150, [&](auto& s) {
    plant = s.deploy(with_plant(builtin, "acrobot"));
    shape = s.deploy(with_actor_layer_dropped(builtin));
  });
  ASSERT_TRUE(r.error.empty()) << r.error;
  EXPECT_EQ(plant.reason, NackReason::bad_plant);
  EXPECT_EQ(shape.reason, NackReason::bad_shape);
  EXPECT_EQ(r.device.steps, 300u);
  ASSERT_EQ(plain.commands.size(), r.commands.size());
  for (std::size_t k = 0; k < r.commands.size(); ++k) ASSERT_EQ(plain.commands[k], r.commands[k]) << k;
}

TEST_F(DeployQemu, KilledMidTransferRestartsControlling) {
  const Bytes good = with_actor_bias_moved(builtin, 0.05f);
  struct PowerCut {};
  {
    imb::hil::QemuLink link(qemu_options());
    imb::hil::HilOptions o;
    o.steps = 100;
    o.between_periods = [&](int k, imbrt::link::LinkSender& tx, imbrt::link::LinkReceiver& rx) -> std::string {
      if (k != 50) return {};
      imb::hil::DeployOptions d;
      d.progress = [](std::size_t done, std::size_t total) {
        if (done * 2 >= total) throw PowerCut{};  // half the blob is in the slot
      };
      imb::hil::DeploySender<imb::hil::QemuLink> sender(link, tx, rx, d);
      try {
        sender.deploy(good);
      } catch (const PowerCut&) {
        return "power cut";
      }
      return {};
    };
    EXPECT_EQ(imb::hil::run_hil_episode(link, o).error, "power cut");
  }  // QEMU is killed here, mid-transfer
  imb::hil::QemuLink again(qemu_options());
  const imb::hil::HilResult r = episode(again, 300, -1, [](auto&) {});
  ASSERT_TRUE(r.error.empty()) << r.error;
  EXPECT_TRUE(r.announced);
  EXPECT_TRUE(r.survived);
  EXPECT_EQ(r.device.steps, 300u);
}

}  // namespace
