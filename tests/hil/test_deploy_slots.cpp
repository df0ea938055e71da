// Deploys that must keep what the device may boot from (issue 23): a
// refused or interrupted deploy keeps the rollback target; the generation
// never wraps; an empty chunk is NACKed; a query or ROLLBACK inside a
// transfer is NACKed busy and leaves it open. Over the fixture of
// tests/hil/deploy_fixture.hpp (the whole link, in one process).
#include <gtest/gtest.h>

#include <string>

#include "tests/hil/deploy_fixture.hpp"

namespace {

using namespace deploy_fixture;
using namespace deploy_test;
using imbrt::link::NackReason;

class DeploySlots : public Deploy {};

// A chunk of length 0: a well-formed frame the link passes on (its length
// field matches its payload); the receiver NACKs it, detail the next offset.
struct EmptyChunkMsg {
  static constexpr imbrt::link::MsgType kType = imbrt::link::MsgType::blob_chunk;
  std::uint32_t offset = 0;
  std::size_t write(std::span<std::byte> p) const {
    for (std::size_t i = 0; i < imbrt::link::kChunkHeaderBytes; ++i) p[i] = std::byte{0};
    imbrt::le::put_u32(p, 0, offset);
    return imbrt::link::kChunkHeaderBytes;  // length 0; chunk_crc 0 (the CRC-32 of no bytes)
  }
};

// Steps of issue 23: A, then B, then BAD (B for another plant, refused):
// the rollback target A must survive the refusal, and a power cycle.
TEST_F(DeploySlots, ARefusedDeployKeepsTheRollbackTarget) {
  const Bytes a = good, b = with_actor_bias_moved(builtin, -0.05f), bad = with_plant(b, "acrobot");
  imb::hil::DeployOutcome out;
  episode(10, 5, [&](auto& s) { out = s.deploy(a); }, 0x101u);
  ASSERT_TRUE(out.ok);
  episode(10, 5, [&](auto& s) { out = s.deploy(b); }, 0x102u);
  ASSERT_TRUE(out.ok);
  episode(10, 5, [&](auto& s) { out = s.deploy(bad); }, 0x103u);
  EXPECT_EQ(out.reason, NackReason::bad_plant);
  boot();
  episode(10, 5, [&](auto& s) { out = s.rollback(); }, 0x104u);
  ASSERT_TRUE(out.ok);
  EXPECT_EQ(out.running_blob, blob_id(a));
  boot();
  EXPECT_EQ(blob_id(Bytes(receiver->running_blob().begin(), receiver->running_blob().end())), blob_id(a));
}

// The same with a transfer cut short by a new session (the host died), then a power cycle.
TEST_F(DeploySlots, AnInterruptedDeployKeepsTheRollbackTarget) {
  const Bytes a = good, b = with_actor_bias_moved(builtin, -0.05f), c = with_actor_bias_moved(builtin, 0.1f);
  imb::hil::DeployOutcome out, o;
  episode(10, 5, [&](auto& s) { out = s.deploy(a); }, 0x201u);
  episode(10, 5, [&](auto& s) { out = s.deploy(b); }, 0x202u);
  ASSERT_TRUE(out.ok);
  const std::uint32_t crc = imbrt::crc32(std::span<const std::byte>(c));
  episode(10, 5, [&](auto& s) {
    Manual::begin(s, c, crc, o);
    for (std::size_t at = 0; at < c.size() / 2; at += 256) Manual::chunk(s, c, at, o);
  }, 0x203u);
  boot();
  EXPECT_EQ(blob_id(Bytes(receiver->running_blob().begin(), receiver->running_blob().end())), blob_id(b));
  episode(10, 5, [&](auto& s) { out = s.rollback(); }, 0x204u);
  ASSERT_TRUE(out.ok);
  EXPECT_EQ(out.running_blob, blob_id(a));
}

// A crafted slot at the last generation: the next deploy must not wrap to
// generation 0 (an older blob would boot after a power cycle); it is refused.
TEST_F(DeploySlots, TheGenerationNeverWraps) {
  // Slot 0 holds `good` at generation 0xFFFFFFFF (the header layout of docs/link-protocol.md §9).
  const std::span<std::byte> r(region);
  std::copy(good.begin(), good.end(), region.begin() + 32);
  imbrt::le::put_u32(r, 0, 0x53424D49u);
  imbrt::le::put_u32(r, 4, 0xFFFFFFFFu);
  imbrt::le::put_u32(r, 8, static_cast<std::uint32_t>(good.size()));
  imbrt::le::put_u32(r, 12, imbrt::crc32(std::span<const std::byte>(good)));
  imbrt::le::put_u32(r, 16, 1);
  imbrt::le::put_u32(r, 20, 0);  // security version and floor: an unsigned blob
  imbrt::le::put_u32(r, 24, 0);
  imbrt::le::put_u32(r, 28, imbrt::crc32(std::span<const std::byte>(r.first(28))));
  boot();
  ASSERT_EQ(boot_slot, 0);
  const Bytes next = with_actor_bias_moved(builtin, -0.05f);
  imb::hil::DeployOutcome out;
  episode(10, 5, [&](auto& s) { out = s.deploy(next); }, 0x301u);
  EXPECT_EQ(std::string(imbrt::link::to_string(out.reason)), "generation_exhausted");
  boot();  // whatever was answered, the boot runs the newest blob the device took
  EXPECT_EQ(blob_id(Bytes(receiver->running_blob().begin(), receiver->running_blob().end())),
            out.ok ? blob_id(next) : blob_id(good));
}

TEST_F(DeploySlots, AnEmptyChunkIsNacked) {
  imb::hil::DeployOutcome o;
  imb::hil::DeployAnswer empty, done;
  const std::uint32_t crc = imbrt::crc32(std::span<const std::byte>(good));
  episode(20, 10, [&](auto& s) {
    Manual::begin(s, good, crc, o);
    Manual::chunk(s, good, 0, o);
    empty = s.exchange_raw(EmptyChunkMsg{256}, o);
    for (std::size_t at = 256; at < good.size(); at += 256) Manual::chunk(s, good, at, o);
    done = Manual::commit(s, good, crc, o);
  });
  ASSERT_TRUE(empty.answered);
  EXPECT_EQ(std::string(imbrt::link::to_string(empty.reply.reason)), "empty_chunk");
  EXPECT_EQ(empty.reply.detail, 256u);
  EXPECT_EQ(done.reply.reason, NackReason::none);  // the transfer went on
}

// Inside a transfer a query and a ROLLBACK are NACKed busy (detail: the
// running blob) and the transfer stays open; outside one they work.
TEST_F(DeploySlots, AQueryOrRollbackInsideATransferIsBusyAndKeepsIt) {
  imb::hil::DeployOutcome o, query, rollback;
  imb::hil::DeployAnswer done;
  const std::uint32_t crc = imbrt::crc32(std::span<const std::byte>(good));
  episode(20, 10, [&](auto& s) {
    Manual::begin(s, good, crc, o);
    for (std::size_t at = 0; at < good.size() / 2; at += 256) Manual::chunk(s, good, at, o);
    query = s.query_running();
    rollback = s.rollback();
    for (std::size_t at = (good.size() / 2 + 255) / 256 * 256; at < good.size(); at += 256) Manual::chunk(s, good, at, o);
    done = Manual::commit(s, good, crc, o);
  });
  EXPECT_EQ(std::string(imbrt::link::to_string(query.reason)), "busy");
  EXPECT_EQ(query.running_blob, blob_id(builtin));
  EXPECT_EQ(std::string(imbrt::link::to_string(rollback.reason)), "busy");
  EXPECT_EQ(rollback.running_blob, blob_id(builtin));
  EXPECT_EQ(done.reply.reason, NackReason::none);
  EXPECT_EQ(done.reply.detail, blob_id(good));
}

}  // namespace
