// Deploys to the real firmware (fw_link_loop) under qemu-system-arm, in the
// middle of a host-in-the-loop episode: a good blob switches between two
// periods with none missed and its actor then controls; refused blobs leave
// the built-in one controlling; QEMU killed (SIGKILL) at points of a deploy
// onto a flash file and started again on it boots the old blob and controls;
// a deploy and a rollback persist across a restart. IMBRT_HIL_FIRMWARE,
// IMBRT_HIL_MACHINE and IMBRT_HIL_BLOB (the firmware's built-in blob) are set
// by tests/hil/CMakeLists.txt.
#include <gtest/gtest.h>
#include <stdlib.h>

#include <chrono>
#include <csignal>
#include <filesystem>
#include <thread>
#include <cmath>
#include <cstdlib>
#include <iostream>
#include <memory>

#include "targets/hil/deploy_host.hpp"
#include "core/plants/cartpole/profile.hpp"
#include "sim/cartpole.hpp"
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
  return imb::hil::run_hil_episode<imbrt::cartpole::Profile, imb::plant::CartPole>(link, o);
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

// Power loss for real: the slots are a flash file (QemuOptions::flash) that
// QEMU maps shared, and QEMU is killed with SIGKILL at points of a deploy of
// blob B over a committed blob A. Each restart on the same file must boot A,
// say so (query_running), and keep the pole up. A power loss inside the
// firmware's 24-byte header write cannot be aimed at from the host; a cut
// at every flash operation is tests/hil/test_slot_power_cut.cpp's.
class DeployQemuFlash : public ::testing::Test {
 protected:
  enum class Cut { after_begin, mid_chunk, before_commit };

  void SetUp() override {
    ASSERT_FALSE(env("IMBRT_HIL_FIRMWARE").empty() || env("IMBRT_HIL_BLOB").empty()) << "set IMBRT_HIL_*";
    builtin = read_bytes(env("IMBRT_HIL_BLOB"));
    ASSERT_FALSE(builtin.empty()) << env("IMBRT_HIL_BLOB");
    char tmpl[] = "/tmp/imb-flash-test-XXXXXX";
    ASSERT_NE(mkdtemp(tmpl), nullptr);
    dir = tmpl;
  }
  void TearDown() override { std::filesystem::remove_all(dir); }

  imb::hil::QemuOptions on_flash() const {
    imb::hil::QemuOptions q = qemu_options();
    q.flash = dir / "flash.img";
    return q;
  }

  // Boots QEMU on the flash, asks which blob runs, then a short episode.
  struct Boot {
    std::uint32_t running = 0;
    imb::hil::HilResult episode;
  };
  Boot boot_and_run(int steps) {
    Boot b;
    imb::hil::QemuLink link(on_flash());
    b.episode = episode(link, steps, 0, [&](auto& s) {
      const imb::hil::DeployOutcome q = s.query_running();
      EXPECT_TRUE(q.ok) << q.error;
      b.running = q.running_blob;
    });
    return b;
  }

  // Deploys `blob` to a QEMU on the flash and kills QEMU at `cut`.
  void deploy_and_kill(const Bytes& blob, Cut cut) {
    imb::hil::QemuLink link(on_flash());
    imb::hil::HilOptions o;
    o.steps = 20;
    o.between_periods = [&](int k, imbrt::link::LinkSender& tx, imbrt::link::LinkReceiver& rx) -> std::string {
      if (k != 10) return {};
      imb::hil::DeploySender<imb::hil::QemuLink> sender(link, tx, rx);
      imb::hil::DeployOutcome out;
      imbrt::link::BlobBeginMsg begin;
      begin.total_length = static_cast<std::uint32_t>(blob.size());
      begin.blob_crc = imbrt::crc32(std::span<const std::byte>(blob));
      EXPECT_EQ(sender.exchange_raw(begin, out).reply.reason, NackReason::none);
      const std::size_t chunk = imbrt::link::kMaxChunkData;
      const std::size_t full_chunks = cut == Cut::after_begin ? 0 : cut == Cut::mid_chunk ? blob.size() / chunk / 2
                                                                                          : (blob.size() + chunk - 1) / chunk;
      for (std::size_t i = 0; i < full_chunks; ++i) {
        imbrt::link::BlobChunkMsg c;
        c.offset = static_cast<std::uint32_t>(i * chunk);
        c.data = std::span<const std::byte>(blob).subspan(c.offset, std::min(chunk, blob.size() - c.offset));
        c.chunk_crc = imbrt::crc32(c.data);
        EXPECT_EQ(sender.exchange_raw(c, out).reply.reason, NackReason::none) << i;
      }
      if (cut == Cut::mid_chunk) {  // half of the next chunk's frame reaches the device, then the power goes
        imbrt::link::BlobChunkMsg c;
        c.offset = static_cast<std::uint32_t>(full_chunks * chunk);
        c.data = std::span<const std::byte>(blob).subspan(c.offset, chunk);
        c.chunk_crc = imbrt::crc32(c.data);
        imbrt::link::EncodedFrame f;
        const std::size_t n = imbrt::link::encode_message(tx, c, f);
        link.write(std::span<const std::byte>(f.data(), n / 2));
        std::this_thread::sleep_for(std::chrono::milliseconds(50));
      }
      link.kill_now();
      return "power cut";
    };
    EXPECT_EQ((imb::hil::run_hil_episode<imbrt::cartpole::Profile, imb::plant::CartPole>(link, o).error), "power cut");
    EXPECT_EQ(link.exit_status(), 128 + SIGKILL);
  }

  std::filesystem::path dir;
  Bytes builtin;
};

TEST_F(DeployQemuFlash, KilledAtEveryStageOfADeployBootsTheOldBlobAndControls) {
  constexpr int kSteps = 150;
  const Bytes a = with_actor_bias_moved(builtin, 0.05f);
  const Bytes b = with_actor_bias_moved(builtin, -0.05f);
  {  // A complete deploy of A, then the power goes at once: the commit was written before its ACK.
    imb::hil::QemuLink link(on_flash());
    imb::hil::DeployOutcome out;
    episode(link, 20, 10, [&](auto& s) {
      out = s.deploy(a);
      link.kill_now();
    });
    ASSERT_TRUE(out.ok) << imbrt::link::to_string(out.reason) << " " << out.error;
    ASSERT_EQ(out.running_blob, blob_id(a));
  }
  const Boot reference = boot_and_run(kSteps);
  ASSERT_TRUE(reference.episode.error.empty()) << reference.episode.error;
  EXPECT_EQ(reference.running, blob_id(a)) << "the complete deploy did not persist";
  EXPECT_TRUE(reference.episode.survived);

  for (const Cut cut : {Cut::after_begin, Cut::mid_chunk, Cut::before_commit}) {
    SCOPED_TRACE(static_cast<int>(cut));
    deploy_and_kill(b, cut);
    const Boot after = boot_and_run(kSteps);
    ASSERT_TRUE(after.episode.error.empty()) << after.episode.error;
    EXPECT_TRUE(after.episode.announced);
    EXPECT_EQ(after.running, blob_id(a));
    EXPECT_TRUE(after.episode.survived);
    EXPECT_EQ(after.episode.device.steps, static_cast<std::uint32_t>(kSteps));
    EXPECT_EQ(after.episode.commands_missing, 0);
    EXPECT_EQ(after.episode.commands, reference.episode.commands);  // A controls, step for step
  }

  {  // A rollback persists too: back to the built-in blob.
    imb::hil::QemuLink link(on_flash());
    imb::hil::DeployOutcome out;
    episode(link, 20, 10, [&](auto& s) { out = s.rollback(); });
    ASSERT_TRUE(out.ok) << imbrt::link::to_string(out.reason) << " " << out.error;
    EXPECT_EQ(out.running_blob, blob_id(builtin));
  }
  const Boot rolled = boot_and_run(kSteps);
  ASSERT_TRUE(rolled.episode.error.empty()) << rolled.episode.error;
  EXPECT_EQ(rolled.running, blob_id(builtin));
  EXPECT_TRUE(rolled.episode.survived);
}

// Issue 23's steps on the firmware: A, B, BAD (refused), then a deploy
// killed mid-transfer; after the restart B runs and ROLLBACK reaches A, not
// the built-in blob, and that persists.
TEST_F(DeployQemuFlash, ARefusedOrKilledDeployKeepsTheRollbackTarget) {
  const Bytes a = with_actor_bias_moved(builtin, 0.05f), b = with_actor_bias_moved(builtin, -0.05f);
  {
    imb::hil::QemuLink link(on_flash());
    imb::hil::DeployOutcome to_a, to_b, bad;
    episode(link, 20, 10, [&](auto& s) {
      to_a = s.deploy(a);
      to_b = s.deploy(b);
      bad = s.deploy(with_plant(b, "acrobot"));
    });
    ASSERT_TRUE(to_a.ok && to_b.ok);
    EXPECT_EQ(bad.reason, NackReason::bad_plant);
  }
  deploy_and_kill(with_actor_bias_moved(builtin, 0.1f), Cut::mid_chunk);
  EXPECT_EQ(boot_and_run(20).running, blob_id(b));
  {
    imb::hil::QemuLink link(on_flash());
    imb::hil::DeployOutcome out;
    episode(link, 20, 10, [&](auto& s) { out = s.rollback(); });
    ASSERT_TRUE(out.ok) << imbrt::link::to_string(out.reason) << " " << out.error;
    EXPECT_EQ(out.running_blob, blob_id(a));
  }
  EXPECT_EQ(boot_and_run(20).running, blob_id(a));
}

// Without a flash file the slots end with QEMU: a restart boots the built-in blob.
TEST_F(DeployQemuFlash, WithoutAFlashFileADeployDoesNotOutliveQemu) {
  {
    imb::hil::QemuLink link(qemu_options());
    imb::hil::DeployOutcome out;
    episode(link, 20, 10, [&](auto& s) { out = s.deploy(with_actor_bias_moved(builtin, 0.05f)); });
    ASSERT_TRUE(out.ok);
  }
  imb::hil::QemuLink again(qemu_options());
  imb::hil::DeployOutcome q;
  const imb::hil::HilResult r = episode(again, 20, 0, [&](auto& s) { q = s.query_running(); });
  ASSERT_TRUE(r.error.empty()) << r.error;
  ASSERT_TRUE(q.ok) << q.error;
  EXPECT_EQ(q.running_blob, blob_id(builtin));
}

}  // namespace
