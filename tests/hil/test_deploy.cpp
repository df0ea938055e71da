// Deploying blobs over the link, in one process over byte queues: the host
// end (targets/hil/deploy_host.hpp) inside a lockstep episode against the
// device end (targets/mps2/link_device.hpp + deploy_receiver.hpp) on three
// RAM-backed slots (targets/mps2/blob_slots.hpp). A good blob switches
// between two periods with no period missed; every refusal names its
// reason and the running blob keeps controlling; a power loss at any point
// of a transfer leaves a slot set the boot selection runs from.
#include <gtest/gtest.h>

#include <algorithm>
#include <tuple>

#include <cmath>
#include <deque>
#include <fstream>
#include <iterator>
#include <vector>

#include "targets/hil/deploy_host.hpp"
#include "targets/hil/hil_episode.hpp"
#include "targets/mps2/blob_slots.hpp"
#include "targets/mps2/cartpole_blob_target.hpp"
#include "targets/mps2/deploy_receiver.hpp"
#include "targets/mps2/link_device.hpp"
#include "tests/hil/hil_test_util.hpp"
#include "tests/hil/deploy_test_util.hpp"

namespace {

using imbrt::link::NackReason;
using hil_test::Queue;
using Step = imbrt::CartpoleControlStep<float, imbrt::DenseViewT>;  // the firmware's: weights read in place
using Target = imbrt::deploy::CartpoleBlobTarget<float>;
using Networks = Target::Networks;
using Receiver = imbrt::deploy::DeployReceiver<Target>;

using hil_test::QueueLink;
using Device = imbrt::link::LinkDevice<imbrt::cartpole::Profile, QueueLink, Step, Receiver>;

// The host's link: waiting runs the device on what the host sent; a power
// cut after `cut_after_bytes` device-read bytes stops the device for good.
struct HostLink {
  Queue& in;
  Queue& out;
  Device* device = nullptr;
  long cut_after_bytes = -1;
  bool read(std::byte& b) { return QueueLink{in, out}.read(b); }
  bool write(std::span<const std::byte> bytes) { return QueueLink{in, out}.write(bytes); }
  bool wait_readable(int) {
    while (in.empty() && !out.empty()) {
      if (cut_after_bytes == 0) return false;  // the device is off
      if (cut_after_bytes > 0) --cut_after_bytes;
      device->poll();
    }
    return !in.empty();
  }
};

using namespace deploy_test;

class Deploy : public ::testing::Test {
 protected:
  void SetUp() override {
    builtin = read_bytes(hil_test::kTrainedBlob);
    ASSERT_FALSE(builtin.empty()) << hil_test::kTrainedBlob;
    // The new blob: the trained one with a different actor (its output bias moved).
    good = with_actor_bias_moved(builtin, 0.05f);
    region.assign(3 * 48 * 1024, std::byte{0xFF});  // never-written memory: no valid header
    boot();
  }

  // Power-on: the boot selection over the slots, then a fresh device.
  void boot() {
    to_device.clear();
    to_host.clear();
    nets = std::make_unique<Networks>();
    slots = std::make_unique<imbrt::deploy::BlobSlots>(region);
    target = std::make_unique<Target>(*nets, builtin);
    ASSERT_EQ(imbrt::load_cartpole_networks<float>(builtin, *nets), imbrt::Status::ok);
    boot_slot = imbrt::deploy::select_boot_slot(*slots, [&](std::span<const std::byte> b) {
      return target->check(b) == NackReason::none;
    });
    if (boot_slot >= 0) target->activate(slots->slot(boot_slot));
    cfg = hil_test::firmware_config(nets->metadata);
    step = std::make_unique<Step>(nets->actor, nets->ve, nets->fallback, cfg);
    receiver = std::make_unique<Receiver>(*slots, *target, boot_slot);
    device = std::make_unique<Device>(
        device_end, *step,
        imbrt::link::device_hello<decltype(Networks::actor), decltype(Networks::ve), decltype(Networks::fallback)>(
            0, nets->metadata, 1),
        *receiver);
    device->announce();
    host_end.device = device.get();
    host_end.cut_after_bytes = -1;
  }

  // An episode of `steps` periods with `deploy(tx, rx)` before period `at`.
  template <class Fn>
  imb::hil::HilResult episode(int steps, int at, Fn deploy, std::uint32_t nonce = 0x1D5EEDu) {
    imb::hil::HilOptions o;
    o.steps = steps;
    o.seed = 11;
    o.session_nonce = nonce;
    o.between_periods = [&](int k, imbrt::link::LinkSender& tx, imbrt::link::LinkReceiver& rx) -> std::string {
      if (k != at) return {};
      imb::hil::DeploySender<HostLink> sender(host_end, tx, rx);
      deploy(sender);
      return {};
    };
    return imb::hil::run_hil_episode(host_end, o);
  }

  // The refused deploy leaves the episode identical to one without a deploy.
  void expect_unchanged_by(const imb::hil::HilResult& r) {
    ASSERT_TRUE(r.error.empty()) << r.error;
    EXPECT_EQ(r.commands_missing, 0);
    EXPECT_EQ(r.device.steps, static_cast<std::uint32_t>(r.steps));
    boot();
    const imb::hil::HilResult plain = episode(r.steps, -1, [](auto&) {});
    ASSERT_EQ(plain.commands.size(), r.commands.size());
    for (std::size_t k = 0; k < r.commands.size(); ++k) ASSERT_EQ(plain.commands[k], r.commands[k]) << k;
    EXPECT_EQ(receiver->switches(), 0u);
  }

  // Every layer of the running networks reads its weights from `blob`.
  bool bound_to(std::span<const std::byte> blob) const {
    auto in = [&](const void* p) {
      const auto* b = static_cast<const std::byte*>(p);
      return !blob.empty() && b >= blob.data() && b < blob.data() + blob.size();
    };
    bool all = true;
    auto layers_in = [&](const auto& model) {
      std::apply([&](const auto&... l) { ((all = all && in(l.weight) && in(l.bias)), ...); }, model.layers);
    };
    layers_in(nets->actor);
    layers_in(nets->ve);
    layers_in(nets->fallback);
    return all;
  }

  Bytes builtin, good, region;
  Queue to_device, to_host;
  QueueLink device_end{to_device, to_host};
  HostLink host_end{to_host, to_device};
  std::unique_ptr<Networks> nets;
  std::unique_ptr<imbrt::deploy::BlobSlots> slots;
  std::unique_ptr<Target> target;
  int boot_slot = -1;
  imbrt::cartpole::ControlConfig cfg;
  std::unique_ptr<Step> step;
  std::unique_ptr<Receiver> receiver;
  std::unique_ptr<Device> device;
};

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

// The host's frames built by hand: a chunk with a wrong CRC, a transfer cut
// short, a whole-blob CRC that does not match, a session that ends mid-transfer.
struct Manual {
  template <class S>
  static imb::hil::DeployAnswer begin(S& s, const Bytes& b, std::uint32_t crc, imb::hil::DeployOutcome& o) {
    imbrt::link::BlobBeginMsg m;
    m.total_length = static_cast<std::uint32_t>(b.size());
    m.blob_crc = crc;
    return s.exchange_raw(m, o);
  }
  template <class S>
  static imb::hil::DeployAnswer chunk(S& s, const Bytes& b, std::size_t at, imb::hil::DeployOutcome& o, std::uint32_t flip = 0) {
    imbrt::link::BlobChunkMsg c;
    c.offset = static_cast<std::uint32_t>(at);
    c.data = std::span<const std::byte>(b).subspan(at, std::min<std::size_t>(256, b.size() - at));
    c.chunk_crc = imbrt::crc32(c.data) ^ flip;
    return s.exchange_raw(c, o);
  }
  template <class S>
  static imb::hil::DeployAnswer commit(S& s, const Bytes& b, std::uint32_t crc, imb::hil::DeployOutcome& o) {
    imbrt::link::BlobCommitMsg m;
    m.total_length = static_cast<std::uint32_t>(b.size());
    m.blob_crc = crc;
    return s.exchange_raw(m, o);
  }
};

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
TEST_F(Deploy, ARefusedDeployKeepsTheRollbackTarget) {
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
TEST_F(Deploy, AnInterruptedDeployKeepsTheRollbackTarget) {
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
TEST_F(Deploy, TheGenerationNeverWraps) {
  // Slot 0 holds `good` at generation 0xFFFFFFFF (the header layout of docs/link-protocol.md §9).
  const std::span<std::byte> r(region);
  std::copy(good.begin(), good.end(), region.begin() + 32);
  imbrt::le::put_u32(r, 0, 0x53424D49u);
  imbrt::le::put_u32(r, 4, 0xFFFFFFFFu);
  imbrt::le::put_u32(r, 8, static_cast<std::uint32_t>(good.size()));
  imbrt::le::put_u32(r, 12, imbrt::crc32(std::span<const std::byte>(good)));
  imbrt::le::put_u32(r, 16, 1);
  imbrt::le::put_u32(r, 20, imbrt::crc32(std::span<const std::byte>(r.first(20))));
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

TEST_F(Deploy, AnEmptyChunkIsNacked) {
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
TEST_F(Deploy, AQueryOrRollbackInsideATransferIsBusyAndKeepsIt) {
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
