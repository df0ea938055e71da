// Deploying blobs over the link, in one process over byte queues: the host
// end (targets/hil/deploy_host.hpp) inside a lockstep episode against the
// device end (targets/mps2/link_device.hpp + deploy_receiver.hpp) on three
// RAM-backed slots (targets/mps2/blob_slots.hpp). A good blob switches
// between two periods with no period missed; every refusal names its
// reason and the running blob keeps controlling; a power loss at any point
// of a transfer leaves a slot set the boot selection runs from.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>

#include "tests/hil/deploy_fixture.hpp"

namespace {

using namespace deploy_fixture;
using namespace deploy_test;
using imbrt::link::NackReason;

TEST_F(Deploy, GoodBlobSwitchesBetweenTwoPeriodsWithNoneMissed) {
  imb::hil::DeployOutcome out;
  const imb::hil::HilResult r = episode(300, 150, [&](auto& s) { out = s.deploy(good); });
  ASSERT_TRUE(r.error.empty()) << r.error;
  ASSERT_TRUE(out.ok) << imbrt::link::to_string(out.reason) << " " << out.error;
  EXPECT_EQ(out.running_blob, blob_id(good));
  EXPECT_TRUE(r.survived);
  EXPECT_EQ(r.commands_missing, 0);
  EXPECT_EQ(r.device.steps, 300u);  // every heartbeat served: no period missed
  EXPECT_EQ(receiver->switches(), 1u);
  EXPECT_EQ(receiver->running_slot(), 0);
  // Before the switch the old actor's commands, after it the new one's.
  boot();
  region.assign(region.size(), std::byte{0xFF});
  boot();
  const imb::hil::HilResult plain = episode(300, -1, [](auto&) {});
  for (int k = 0; k < 150; ++k) ASSERT_EQ(plain.commands[k], r.commands[k]) << k;
  EXPECT_NE(plain.commands[150], r.commands[150]);
}

TEST_F(Deploy, TheNewestValidSlotRunsAtBootAndRollbackReturnsToThePrevious) {
  imb::hil::DeployOutcome out;
  episode(20, 5, [&](auto& s) { out = s.deploy(good); });
  ASSERT_TRUE(out.ok);
  boot();
  EXPECT_EQ(boot_slot, 0);
  // A second blob goes to the other slot; rollback returns to the first, then to the built-in one.
  const Bytes third = with_actor_bias_moved(builtin, -0.05f);
  episode(20, 5, [&](auto& s) { out = s.deploy(third); }, 0x2222u);
  ASSERT_TRUE(out.ok);
  EXPECT_EQ(receiver->running_slot(), 1);
  boot();
  EXPECT_EQ(boot_slot, 1);
  episode(20, 5, [&](auto& s) { out = s.rollback(); }, 0x3333u);
  ASSERT_TRUE(out.ok);
  EXPECT_EQ(out.running_blob, blob_id(good));
  EXPECT_EQ(receiver->running_slot(), 0);
  boot();
  EXPECT_EQ(boot_slot, 0);  // the rollback persists
  episode(20, 5, [&](auto& s) { out = s.rollback(); }, 0x4444u);
  ASSERT_TRUE(out.ok);
  EXPECT_EQ(out.running_blob, blob_id(builtin));
  EXPECT_EQ(receiver->running_slot(), -1);
  episode(20, 5, [&](auto& s) { out = s.rollback(); }, 0x5555u);
  EXPECT_FALSE(out.ok);
  EXPECT_EQ(out.reason, NackReason::no_previous);
}

// The networks read their weights in place: they point into the running
// blob, and no deploy, refused or not, ever writes that blob.
TEST_F(Deploy, TheRunningBlobIsNeverWrittenWhileTheNetworksReadIt) {
  EXPECT_TRUE(bound_to(builtin));
  imb::hil::DeployOutcome out;
  episode(20, 5, [&](auto& s) { out = s.deploy(good); });
  ASSERT_TRUE(out.ok);
  ASSERT_EQ(receiver->running_slot(), 0);
  EXPECT_TRUE(bound_to(slots->slot(0)));
  const Bytes running(slots->slot(0).begin(), slots->slot(0).end());
  // A refused transfer goes to the other slot; the running one keeps its bytes.
  episode(20, 5, [&](auto& s) { out = s.deploy(with_actor_layer_dropped(builtin)); }, 0x2222u);
  EXPECT_FALSE(out.ok);
  ASSERT_EQ(receiver->running_slot(), 0);
  EXPECT_TRUE(bound_to(slots->slot(0)));
  EXPECT_TRUE(std::equal(running.begin(), running.end(), slots->slot(0).begin()));
  // The next good blob lands in slot 1 and the networks move there at the switch.
  const Bytes third = with_actor_bias_moved(builtin, -0.05f);
  episode(20, 5, [&](auto& s) { out = s.deploy(third); }, 0x3333u);
  ASSERT_TRUE(out.ok);
  ASSERT_EQ(receiver->running_slot(), 1);
  EXPECT_TRUE(bound_to(slots->slot(1)));
  EXPECT_FALSE(bound_to(slots->data(0)));
  // Rollback: bound to slot 0 again before slot 1 (revoked) can be rewritten.
  episode(20, 5, [&](auto& s) { out = s.rollback(); }, 0x4444u);
  ASSERT_TRUE(out.ok);
  ASSERT_EQ(receiver->running_slot(), 0);
  EXPECT_TRUE(bound_to(slots->slot(0)));
}

TEST_F(Deploy, AV1BlobIsRefusedAsUnsupported) {
  const Bytes v1 = as_v1(good);  // valid, same values, but no alignment guarantee
  imb::hil::DeployOutcome out;
  const imb::hil::HilResult r = episode(200, 100, [&](auto& s) { out = s.deploy(v1); });
  EXPECT_EQ(out.reason, NackReason::unsupported);
  expect_unchanged_by(r);
}

TEST_F(Deploy, BootPicksTheNewestGenerationWhicheverSlotItIsIn) {
  const Bytes third = with_actor_bias_moved(builtin, -0.05f);
  imb::hil::DeployOutcome out;
  std::uint32_t nonce = 0x100;
  const Bytes fourth = with_actor_bias_moved(builtin, 0.1f);
  // slot 0 (generation 1), slot 1 (2), slot 2 (3), slot 0 again (4): the oldest, neither running nor the rollback target
  const Bytes* const in_order[] = {&good, &third, &fourth, &good};
  for (const Bytes* b : in_order) {
    episode(10, 5, [&](auto& s) { out = s.deploy(*b); }, ++nonce);
    ASSERT_TRUE(out.ok);
    boot();
  }
  EXPECT_EQ(boot_slot, 0);
  EXPECT_EQ(imbrt::le::u32(slots->slot(0), slots->slot(0).size() - 4), blob_id(good));
}

// Each refusal: its reason, no switch, and the old blob's commands throughout.
TEST_F(Deploy, WrongShapeIsRefused) {
  const Bytes wrong = with_actor_layer_dropped(builtin);
  imb::hil::DeployOutcome out;
  const imb::hil::HilResult r = episode(200, 100, [&](auto& s) { out = s.deploy(wrong); });
  EXPECT_EQ(out.reason, NackReason::bad_shape);
  expect_unchanged_by(r);
}

TEST_F(Deploy, WrongPlantIsRefused) {
  const Bytes wrong = with_plant(builtin, "acrobot");
  imb::hil::DeployOutcome out;
  const imb::hil::HilResult r = episode(200, 100, [&](auto& s) { out = s.deploy(wrong); });
  EXPECT_EQ(out.reason, NackReason::bad_plant);
  expect_unchanged_by(r);
}

TEST_F(Deploy, TooLargeIsRefused) {
  Bytes big(slots->capacity() + 1, std::byte{1});
  imb::hil::DeployOutcome out;
  const imb::hil::HilResult r = episode(200, 100, [&](auto& s) { out = s.deploy(big); });
  EXPECT_EQ(out.reason, NackReason::too_large);
  expect_unchanged_by(r);
}


TEST_F(Deploy, BadChunkCrcIsRefusedAndTheRetryIsTaken) {
  imb::hil::DeployOutcome o;
  imb::hil::DeployAnswer bad, retry, done;
  const std::uint32_t crc = imbrt::crc32(std::span<const std::byte>(good));
  const imb::hil::HilResult r = episode(200, 100, [&](auto& s) {
    Manual::begin(s, good, crc, o);
    bad = Manual::chunk(s, good, 0, o, 1);
    retry = Manual::chunk(s, good, 0, o);
    for (std::size_t at = 256; at < good.size(); at += 256) Manual::chunk(s, good, at, o, at == 512 ? 4 : 0);
    done = Manual::commit(s, good, crc, o);  // chunk 512 was refused and not retried, so the rest was out of order
  });
  EXPECT_EQ(bad.reply.reason, NackReason::bad_chunk_crc);
  EXPECT_EQ(retry.reply.reason, NackReason::none);
  EXPECT_EQ(retry.reply.detail, 256u);
  EXPECT_EQ(done.reply.reason, NackReason::truncated);
  expect_unchanged_by(r);
}

TEST_F(Deploy, TruncatedIsRefused) {
  imb::hil::DeployAnswer done;
  imb::hil::DeployOutcome o;
  const std::uint32_t crc = imbrt::crc32(std::span<const std::byte>(good));
  const imb::hil::HilResult r = episode(200, 100, [&](auto& s) {
    Manual::begin(s, good, crc, o);
    for (std::size_t at = 0; at + 256 < good.size(); at += 256) Manual::chunk(s, good, at, o);  // the last one never comes
    done = Manual::commit(s, good, crc, o);
  });
  EXPECT_EQ(done.reply.reason, NackReason::truncated);
  expect_unchanged_by(r);
}

TEST_F(Deploy, BadWholeCrcIsRefused) {
  imb::hil::DeployAnswer done, announced_wrong;
  imb::hil::DeployOutcome o;
  Bytes altered = good;
  altered[1000] ^= std::byte{0x10};  // every chunk intact as sent, the blob not the one announced
  const std::uint32_t crc = imbrt::crc32(std::span<const std::byte>(good));
  const imb::hil::HilResult r = episode(200, 100, [&](auto& s) {
    Manual::begin(s, altered, crc, o);
    for (std::size_t at = 0; at < altered.size(); at += 256) Manual::chunk(s, altered, at, o);
    done = Manual::commit(s, altered, crc, o);
    // A valid blob under a wrong whole CRC: only the link's whole-blob check sees it.
    Manual::begin(s, good, crc ^ 1u, o);
    for (std::size_t at = 0; at < good.size(); at += 256) Manual::chunk(s, good, at, o);
    announced_wrong = Manual::commit(s, good, crc ^ 1u, o);
  });
  EXPECT_EQ(done.reply.reason, NackReason::bad_blob_crc);
  EXPECT_EQ(announced_wrong.reply.reason, NackReason::bad_blob_crc);
  expect_unchanged_by(r);
}

TEST_F(Deploy, InterruptedByANewSessionIsRefused) {
  imb::hil::DeployOutcome o;
  const std::uint32_t crc = imbrt::crc32(std::span<const std::byte>(good));
  episode(50, 20, [&](auto& s) {
    Manual::begin(s, good, crc, o);
    for (std::size_t at = 0; at < good.size() / 2; at += 256) Manual::chunk(s, good, at, o);
  });
  // The host restarts (a new session) and sends the rest and the commit.
  imb::hil::DeployAnswer rest, done;
  const imb::hil::HilResult r = episode(200, 100, [&](auto& s) {
    rest = Manual::chunk(s, good, (good.size() / 2 / 256 + 1) * 256, o);
    done = Manual::commit(s, good, crc, o);
  }, 0x7777u);
  ASSERT_TRUE(r.error.empty()) << r.error;
  EXPECT_EQ(rest.reply.reason, NackReason::bad_offset);
  EXPECT_EQ(done.reply.reason, NackReason::bad_offset);
  EXPECT_EQ(receiver->switches(), 0u);
  EXPECT_EQ(receiver->running_slot(), -1);
  EXPECT_EQ(r.commands_missing, 0);
}

// Power lost at many points of a transfer onto a set that already holds a
// committed blob: every restart boots the committed blob (or, with no slot
// committed yet, the built-in one) and controls a full episode.
TEST_F(Deploy, PowerLossAtAnyPointLeavesABootableControllingTarget) {
  imb::hil::DeployOutcome out;
  episode(20, 5, [&](auto& s) { out = s.deploy(good); });
  ASSERT_TRUE(out.ok);
  const Bytes next = with_actor_bias_moved(builtin, -0.05f);
  for (long cut : {1L, 40L, 300L, 5000L, 20000L, 38000L, 41000L, 41500L}) {
    SCOPED_TRACE(cut);
    boot();
    ASSERT_EQ(boot_slot, 0);
    imb::hil::DeployOutcome interrupted;
    episode(10, 5, [&](auto& s) {
      host_end.cut_after_bytes = cut;
      interrupted = s.deploy(next);
    });
    boot();  // power back
    EXPECT_GE(boot_slot, 0);
    const int booted = boot_slot;
    const imb::hil::HilResult r = episode(300, -1, [](auto&) {}, 0x9000u + static_cast<std::uint32_t>(cut));
    ASSERT_TRUE(r.error.empty()) << r.error;
    EXPECT_TRUE(r.survived);
    if (booted == 1) {  // the commit landed before the cut: put the set back for the next cut
      EXPECT_TRUE(interrupted.ok || !interrupted.error.empty());
      region.assign(region.size(), std::byte{0xFF});
      boot();
      episode(20, 5, [&](auto& s) { out = s.deploy(good); });
      ASSERT_TRUE(out.ok);
    }
  }
}

// The wire cost of the 37 KB cart-pole blob: bytes sent, and the time they
// take at 115,200 baud (10 bits a byte) — the lockstep link here, like
// QEMU's UART, is not rate-limited, so the time is computed from the bytes.
TEST_F(Deploy, TheCartpoleBlobFitsInFiveSecondsAt115200Baud) {
  imb::hil::DeployOutcome out;
  episode(20, 5, [&](auto& s) { out = s.deploy(good); });
  ASSERT_TRUE(out.ok);
  const double seconds = static_cast<double>(out.wire_bytes) * 10.0 / 115200.0;
  std::printf("deploy of %zu bytes: %d frames, %zu bytes down (%.2f s at 115200 baud)\n", good.size(), out.frames,
              out.wire_bytes, seconds);
  EXPECT_LT(seconds, 5.0);
}

}  // namespace