// MCUboot's test for the deploy slots: the power fails at EVERY flash
// operation (erase or write) of a deploy, a refused deploy and a rollback —
// torn half-way through that operation, or right after it — and the device
// reboots by running the boot selection on what the flash holds. After each
// cut: the device boots a fully valid blob, the old one or the new one byte
// for byte (never none when one existed, never a mix), and ROLLBACK still
// reaches the blob before it. Every blob is signed (core/signature/), on a
// release firmware: the booted slot must pass the signature check, and a
// deploy that raises the security version leaves the stored minimum (held in
// the slot headers) either before or after, never lower. Over the device code itself (blob_slots.hpp,
// deploy_receiver.hpp, plant_blob_target.hpp) on a simulated flash that
// counts the operations; frames go straight to the receiver.
#include <gtest/gtest.h>

#include <array>
#include <map>
#include <cstdio>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "core/base/crc32.hpp"
#include "core/link/messages.hpp"
#include "core/nn/fixed16.hpp"
#include "targets/mps2/blob_slots.hpp"
#include "core/plants/cartpole/runtime.hpp"
#include "targets/mps2/plant_blob_target.hpp"
#include "targets/mps2/deploy_receiver.hpp"
#include "tests/hil/deploy_test_util.hpp"

namespace {

using namespace deploy_test;
using imbrt::link::NackReason;

// The power supply: operation `cut_at` (1-based; -1 never) is torn — `tear`
// of its bytes land (half: torn mid-write; all: the power goes right after
// it) — and nothing lands after it.
struct Power {
  enum class Tear { half, all };
  long ops = 0;
  long cut_at = -1;
  Tear tear = Tear::half;
  bool on() const { return cut_at < 0 || ops < cut_at; }
};

// Flash that counts operations and obeys the power supply.
struct CountingFlash {
  Power* power = nullptr;
  void erase(std::span<std::byte> range) {
    const std::size_t n = landing(range.size());
    for (std::size_t i = 0; i < n; ++i) range[i] = std::byte{0};
  }
  void write(std::span<std::byte> to, std::span<const std::byte> from) {
    const std::size_t n = landing(from.size());
    for (std::size_t i = 0; i < n; ++i) to[i] = from[i];
  }
  // How many of an operation's `bytes` reach the flash.
  std::size_t landing(std::size_t bytes) {
    if (!power->on()) return 0;
    ++power->ops;
    if (power->ops != power->cut_at) return bytes;
    return power->tear == Power::Tear::half ? bytes / 2 : bytes;
  }
};

using Slots = imbrt::deploy::BlobSlotsT<CountingFlash>;

// One power-on of the device on `region`: the firmware's boot (fw_link_loop.cpp).
template <class S>
struct Device {
  using Target = imbrt::deploy::PlantBlobTarget<imbrt::cartpole::Profile, S>;
  std::unique_ptr<typename Target::Networks> nets = std::make_unique<typename Target::Networks>();
  Target target;
  Slots slots;
  std::optional<imbrt::deploy::DeployReceiver<Target, Slots>> receiver;
  std::uint16_t sequence = 0;

  Device(Bytes& region, const Bytes& builtin, Power& power, const imbrt::signature::PublicKey& key)
      : target(*nets, builtin), slots(region, CountingFlash{&power}) {
    EXPECT_EQ(imbrt::load_cartpole_networks<S>(builtin, *nets), imbrt::Status::ok);
    receiver.emplace(slots, target, imbrt::deploy::DeployTrust{&key, false});  // a release firmware's boot
  }

  // The running slot's image passes the signature check with the firmware's key (built-in blob: true).
  bool running_correctly_signed(const imbrt::signature::PublicKey& key) const {
    if (receiver->running_slot() < 0) return true;
    const imbrt::signature::ImageCheck c = imbrt::signature::check_image(
        slots.slot(receiver->running_slot()), imbrt::signature::TrustPolicy{&key, false, 0});
    return c.verdict == imbrt::signature::Verdict::ok && c.is_signed;
  }

  Bytes running() const {
    const std::span<const std::byte> b = receiver->running_blob();
    return Bytes(b.begin(), b.end());
  }

  template <class M>
  imbrt::deploy::DeployReply send(const M& m) {
    std::array<std::byte, imbrt::link::kMaxPayloadBytes> storage{};
    imbrt::link::RawFrame f;
    f.header.type = M::kType;
    f.header.sequence = ++sequence;
    f.payload = std::span<const std::byte>(storage.data(), m.write(storage));
    return receiver->on_frame(f);
  }

  // BLOB_BEGIN, 256-byte chunks, BLOB_COMMIT: the commit's answer.
  NackReason deploy(const Bytes& blob) {
    const std::uint32_t crc = imbrt::crc32(std::span<const std::byte>(blob));
    imbrt::link::BlobBeginMsg begin;
    begin.total_length = static_cast<std::uint32_t>(blob.size());
    begin.blob_crc = crc;
    if (const NackReason r = send(begin).reason; r != NackReason::none) return r;
    for (std::size_t at = 0; at < blob.size(); at += imbrt::link::kMaxChunkData) {
      imbrt::link::BlobChunkMsg c;
      c.offset = static_cast<std::uint32_t>(at);
      c.data = std::span<const std::byte>(blob).subspan(at, std::min(imbrt::link::kMaxChunkData, blob.size() - at));
      c.chunk_crc = imbrt::crc32(c.data);
      if (const NackReason r = send(c).reason; r != NackReason::none) return r;
    }
    return send(imbrt::link::BlobCommitMsg{begin.total_length, crc}).reason;
  }
  NackReason rollback() { return send(imbrt::link::BlobCommitMsg{0, 0}).reason; }
};

struct Tally {
  int cut_points = 0, bricked = 0, lost_rollback_targets = 0;
};

template <class S>
class PowerCut {
 public:
  explicit PowerCut(Bytes builtin) : builtin_(std::move(builtin)) {
    older_ = with_actor_bias_moved(builtin_, 0.02f);
    previous_ = with_actor_bias_moved(builtin_, 0.05f);
    running_ = with_actor_bias_moved(builtin_, -0.05f);
    next_ = with_actor_bias_moved(builtin_, 0.1f);
    refused_ = with_plant(next_, "acrobot");
    newer_ = with_actor_bias_moved(builtin_, 0.2f);
    // All signed at security version 2 (rollbacks among them allowed); `newer_` at 3 raises the minimum.
    for (const Bytes* b : {&older_, &previous_, &running_, &next_, &refused_}) images_[b] = signed_image(*b, key_, 2);
    images_[&newer_] = signed_image(newer_, key_, 3);
    for (const Bytes* a : {&builtin_, &older_, &previous_, &running_})
      for (const Bytes* b : {&older_, &previous_, &running_, &next_})
        if (a != b) {
          EXPECT_NE(*a, *b) << "two test blobs are the same";
        }
    // Three committed slots: `older_`, `previous_` (the rollback target),
    // `running_`; the next deploy stages over the oldest, `older_`.
    prepared_.assign(3 * 40 * 1024, std::byte{0xFF});
    Power power;
    Device<S> d(prepared_, builtin_, power, key_.pub);
    for (const Bytes* b : {&older_, &previous_, &running_}) EXPECT_EQ(d.deploy(image(*b)), NackReason::none);
    EXPECT_EQ(d.running(), running_);
  }

  // `act` on the prepared device, cut at each of its operations (both
  // tears); after each, the boot runs `before` or `after`, and ROLLBACK
  // from there reaches the blob before it. Returns the operations `act` has.
  template <class Act, class Then>
  long every_cut(Act act, Then then, const Bytes& before, const Bytes& before_previous, const Bytes& after,
                 const Bytes& after_previous, bool after_raises_minimum = false) {
    const long total = operations(act);
    EXPECT_GT(total, 0);
    for (long n = 1; n <= total; ++n) {
      for (Power::Tear tear : {Power::Tear::half, Power::Tear::all}) {
        SCOPED_TRACE("cut at operation " + std::to_string(n) + (tear == Power::Tear::half ? " (torn)" : " (after)"));
        Bytes region = prepared_;
        Power power{0, n, tear};
        {
          Device<S> d(region, builtin_, power, key_.pub);
          act(d);
        }
        Power restored;
        {
          Device<S> d(region, builtin_, restored, key_.pub);
          then(d);
        }
        check_boot(region, before, before_previous, after, after_previous, after_raises_minimum);
      }
    }
    return total;
  }

  const Bytes& older() const { return older_; }
  const Bytes& previous() const { return previous_; }
  const Bytes& running() const { return running_; }
  const Bytes& next() const { return next_; }
  const Bytes& refused() const { return refused_; }
  const Bytes& newer() const { return newer_; }
  // The signed image of one of the blobs above.
  const Bytes& image(const Bytes& blob) const { return images_.at(&blob); }
  const Tally& tally() const { return tally_; }

 private:
  template <class Act>
  long operations(Act act) {
    Bytes region = prepared_;
    Power power;
    Device<S> d(region, builtin_, power, key_.pub);
    act(d);
    return power.ops;
  }

  void check_boot(Bytes& region, const Bytes& before, const Bytes& before_previous, const Bytes& after,
                  const Bytes& after_previous, bool after_raises_minimum) {
    ++tally_.cut_points;
    Power power;
    Device<S> d(region, builtin_, power, key_.pub);
    const Bytes booted = d.running();
    const bool valid = d.target.check(booted) == NackReason::none && d.running_correctly_signed(key_.pub);
    const bool is_before = booted == before, is_after = booted == after;
    EXPECT_TRUE(valid);
    EXPECT_TRUE(is_before || is_after) << "booted neither the old nor the new blob";
    if (!valid || !(is_before || is_after)) {
      ++tally_.bricked;
      return;
    }
    // The stored minimum is the old one or the new one, as the booted blob says.
    const bool raised = after_raises_minimum && is_after;
    EXPECT_EQ(d.receiver->security_floor(), raised ? 3u : 2u);
    if (raised) {  // the rollback target (version 2) is below the new minimum: refused, nothing changes
      EXPECT_EQ(d.rollback(), NackReason::old_version);
      EXPECT_EQ(d.running(), after);
      return;
    }
    EXPECT_EQ(d.rollback(), NackReason::none);
    const bool reached = d.running() == (is_before ? before_previous : after_previous);
    EXPECT_TRUE(reached) << "ROLLBACK after the cut does not reach the blob before the one booted";
    if (!reached) ++tally_.lost_rollback_targets;
  }

  TestKey key_;
  Bytes builtin_, older_, previous_, running_, next_, refused_, newer_, prepared_;
  std::map<const Bytes*, Bytes> images_;
  Tally tally_;
};

template <class S>
void every_operation_of_a_deploy_a_refused_deploy_and_a_rollback(const Bytes& builtin, const char* name) {
  PowerCut<S> t(builtin);
  auto nothing = [](Device<S>&) {};
  // A deploy of `next`: the device runs `running` (rollback: `previous`) or `next` (rollback: `running`).
  const long deploy_ops = t.every_cut([&](Device<S>& d) { d.deploy(t.image(t.next())); }, nothing, t.running(),
                                      t.previous(), t.next(), t.running());
  // The same deploy cut, then a refused deploy after the reboot: nothing changes.
  t.every_cut([&](Device<S>& d) { d.deploy(t.image(t.next())); },
              [&](Device<S>& d) { EXPECT_EQ(d.deploy(t.image(t.refused())), NackReason::bad_plant); }, t.running(),
              t.previous(), t.next(), t.running());
  // A refused deploy cut anywhere: still `running`, rollback `previous`.
  const long refused_ops = t.every_cut([&](Device<S>& d) { d.deploy(t.image(t.refused())); }, nothing, t.running(),
                                       t.previous(), t.running(), t.previous());
  // A deploy that raises the security version (2 -> 3), cut anywhere: the
  // minimum in flash is 2 with `running` booted, 3 with `newer` booted.
  const long raising_ops = t.every_cut([&](Device<S>& d) { d.deploy(t.image(t.newer())); }, nothing, t.running(),
                                       t.previous(), t.newer(), t.running(), true);
  // A rollback cut anywhere: `running` (rollback: `previous`) or `previous` (rollback: `older`).
  const long rollback_ops = t.every_cut([&](Device<S>& d) { EXPECT_EQ(d.rollback(), NackReason::none); }, nothing,
                                        t.running(), t.previous(), t.previous(), t.older());
  const Tally& n = t.tally();
  std::printf("%s: operations per deploy %ld, refused deploy %ld, rollback %ld, version-raising deploy %ld; %d cut "
              "points, %d bricked, %d lost rollback targets\n",
              name, deploy_ops, refused_ops, rollback_ops, raising_ops, n.cut_points, n.bricked,
              n.lost_rollback_targets);
  EXPECT_EQ(n.cut_points, 2 * (2 * deploy_ops + refused_ops + rollback_ops + raising_ops));
  EXPECT_EQ(n.bricked, 0);
  EXPECT_EQ(n.lost_rollback_targets, 0);
}

TEST(SlotPowerCut, EveryOperationOfTheFloatBlobsDeploy) {
  const Bytes blob = read_bytes(IMBRT_TEST_DATA_DIR "/trained_cartpole.imb");
  ASSERT_FALSE(blob.empty());
  every_operation_of_a_deploy_a_refused_deploy_and_a_rollback<float>(blob, "float");
}

TEST(SlotPowerCut, EveryOperationOfTheFixed16BlobsDeploy) {
  const Bytes blob = read_bytes(IMBRT_FIXED_BLOB);
  ASSERT_FALSE(blob.empty()) << IMBRT_FIXED_BLOB;
  every_operation_of_a_deploy_a_refused_deploy_and_a_rollback<imbrt::Fixed16>(blob, "fixed16");
}

// Issue 23's forgeries on a release firmware running B (rollback target A,
// both signed at security version 3): each is refused with its own reason,
// and the running blob, the rollback target and their slots' bytes stay as
// they were.
TEST(SignedDeploy, EachForgeryIsRefusedWithItsOwnReasonAndChangesNothing) {
  const Bytes builtin = read_bytes(IMBRT_TEST_DATA_DIR "/trained_cartpole.imb");
  ASSERT_FALSE(builtin.empty());
  const TestKey key, other_key;
  const Bytes a = with_actor_bias_moved(builtin, 0.05f), b = with_actor_bias_moved(builtin, -0.05f);
  const Bytes c = with_actor_bias_moved(builtin, 0.1f);
  Bytes region(3 * 40 * 1024, std::byte{0xFF});
  Power power;
  Device<float> d(region, builtin, power, key.pub);
  ASSERT_EQ(d.deploy(signed_image(a, key, 3)), NackReason::none);
  ASSERT_EQ(d.deploy(signed_image(b, key, 3)), NackReason::none);
  const int running = d.receiver->running_slot(), target = d.receiver->rollback_target();
  ASSERT_GE(target, 0);
  const auto slot_bytes = [&](int i) { const auto s = d.slots.slot(i); return Bytes(s.begin(), s.end()); };
  const Bytes running_slot = slot_bytes(running), target_slot = slot_bytes(target);

  Bytes forged_weights = signed_image(c, key, 3);
  forged_weights[1000] ^= std::byte{0x01};  // a weight changed after signing
  Bytes forged_version = signed_image(c, key, 3);
  forged_version[c.size() + imbrt::signature::field::kSecurityVersion] = std::byte{9};  // claims version 9
  const Bytes signed_c = signed_image(c, key, 3);
  const Bytes truncated(signed_c.begin(), signed_c.end() - 10);
  Bytes other_key_with_our_id = signed_image(c, other_key, 3);
  const auto id = imbrt::signature::key_id_of(key.pub);
  for (std::size_t i = 0; i < id.size(); ++i)
    other_key_with_our_id[c.size() + imbrt::signature::field::kKeyId + i] = static_cast<std::byte>(id[i]);
  const struct {
    const char* what;
    Bytes image;
    NackReason want;
  } cases[] = {
      {"forged weights", forged_weights, NackReason::bad_signature},
      {"forged version", forged_version, NackReason::bad_signature},
      {"truncated", truncated, NackReason::truncated},
      {"resigned with another key", signed_image(c, other_key, 3), NackReason::wrong_key},
      {"another key, our key id", other_key_with_our_id, NackReason::bad_signature},
      {"replayed old version", signed_image(c, key, 2), NackReason::old_version},
      {"wrong plant", signed_image(with_plant(c, "acrobot"), key, 3), NackReason::bad_plant},
      {"unsigned", c, NackReason::unsigned_refused},
  };
  for (const auto& k : cases) {
    SCOPED_TRACE(k.what);
    EXPECT_EQ(std::string(imbrt::link::to_string(d.deploy(k.image))), imbrt::link::to_string(k.want));
    EXPECT_EQ(d.running(), b);
    EXPECT_EQ(d.receiver->running_slot(), running);
    EXPECT_EQ(d.receiver->rollback_target(), target);
    EXPECT_EQ(slot_bytes(running), running_slot);
    EXPECT_EQ(slot_bytes(target), target_slot);
  }
  EXPECT_EQ(d.receiver->security_floor(), 3u);
  // A fresh boot of the same flash agrees, and ROLLBACK reaches A.
  Device<float> rebooted(region, builtin, power, key.pub);
  EXPECT_EQ(rebooted.running(), b);
  EXPECT_EQ(rebooted.rollback(), NackReason::none);
  EXPECT_EQ(rebooted.running(), a);
}

// Unsigned blobs run only on a development firmware, which still checks
// signed ones; a release firmware refuses them (above).
TEST(SignedDeploy, ADevelopmentFirmwareTakesUnsignedBlobsAndStillChecksSignedOnes) {
  const Bytes builtin = read_bytes(IMBRT_TEST_DATA_DIR "/trained_cartpole.imb");
  const TestKey key, other_key;
  const Bytes a = with_actor_bias_moved(builtin, 0.05f);
  Bytes region(3 * 40 * 1024, std::byte{0xFF});
  Power power;
  Device<float> d(region, builtin, power, key.pub);
  d.receiver.emplace(d.slots, d.target, imbrt::deploy::DeployTrust{&key.pub, true});
  EXPECT_EQ(d.deploy(signed_image(a, other_key, 1)), NackReason::wrong_key);
  EXPECT_EQ(d.deploy(a), NackReason::none);
  EXPECT_EQ(d.running(), a);
  EXPECT_EQ(d.deploy(signed_image(a, key, 1)), NackReason::none);
  EXPECT_EQ(d.receiver->security_floor(), 1u);
}

}  // namespace
