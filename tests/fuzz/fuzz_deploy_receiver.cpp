// libFuzzer target: the device end of a deploy (targets/mps2/deploy_receiver.hpp)
// over a small three-slot region (three 96-byte slots), fed arbitrary sequences of
// BLOB_BEGIN / BLOB_CHUNK / BLOB_COMMIT / ROLLBACK / query frames (well-formed
// or not, right CRCs or not), session ends, and power losses, each of which
// may tear the last operation's writes at any byte (the slots are written in
// ascending address order). The target's "validation" is a cheap stand-in
// for the cart-pole's: at least 8 bytes, a CRC-32 trailer over the rest (so
// blob_identity names a blob), first byte below 0xF0 (else bad_plant).
// Invariants:
//   - every committed slot the region holds passes the validation;
//   - the running blob changes only on an ACKed commit or rollback; a commit
//     ACK switches to a blob whose length and CRC are the commit's;
//   - every answer to a BLOB_COMMIT names the running blob (its identity);
//   - a frame that does not switch leaves the rollback target (the slot a
//     ROLLBACK would switch to) that same slot with the same bytes;
//   - the running slot's bytes are the running blob's, and the slot a boot
//     would pick is the running one;
//   - after a power loss the target boots the blob running before the last
//     operation or, if that operation was torn, the one after it: nothing else.
#include <fuzzer/FuzzedDataProvider.h>

#include <algorithm>
#include <array>
#include <cstdlib>
#include <cstring>
#include <optional>
#include <vector>

#include "core/base/byte_io.hpp"
#include "core/base/crc32.hpp"
#include "targets/mps2/blob_slots.hpp"
#include "targets/mps2/deploy_receiver.hpp"

namespace {

using namespace imbrt;
using Bytes = std::vector<std::byte>;
using link::NackReason;

void require(bool ok) {
  if (!ok) std::abort();
}

NackReason stand_in_check(std::span<const std::byte> b) {
  if (b.size() < 8) return NackReason::truncated;
  if (crc32(b.first(b.size() - 4)) != le::u32(b, b.size() - 4)) return NackReason::bad_blob_crc;
  return static_cast<std::uint8_t>(b[0]) >= 0xF0 ? NackReason::bad_plant : NackReason::none;
}

// Makes `b` a blob by the stand-in's rule (its last 4 bytes the CRC of the rest).
void seal_blob(Bytes& b) {
  if (b.size() < 8) return;
  le::put_u32(std::span<std::byte>(b), b.size() - 4, crc32(std::span<const std::byte>(b).first(b.size() - 4)));
}

const Bytes& builtin_blob() {
  static const Bytes b = [] {
    Bytes x(16, std::byte{0x42});
    seal_blob(x);
    return x;
  }();
  return b;
}

struct StandInTarget {
  Bytes active = builtin_blob();
  int activations = 0;
  NackReason check(std::span<const std::byte> b) const { return stand_in_check(b); }
  void activate(std::span<const std::byte> b) {
    require(check(b) == NackReason::none);  // the receiver's contract: only after check said none
    active.assign(b.begin(), b.end());
    ++activations;
  }
  std::span<const std::byte> builtin() const { return builtin_blob(); }
};

using Receiver = deploy::DeployReceiver<StandInTarget>;
constexpr std::size_t kRegionBytes = 3 * (deploy::SlotHeader::kBytes + 96);

// A frame of `type` with `payload` (RawFrame only points at it).
struct Frame {
  link::RawFrame raw;
  std::array<std::byte, 300> storage{};
  template <class M>
  explicit Frame(const M& m, std::uint16_t sequence) {
    raw.header.type = M::kType;
    raw.header.sequence = sequence;
    raw.payload = std::span<const std::byte>(storage.data(), m.write(storage));
  }
};

class Harness {
 public:
  explicit Harness(FuzzedDataProvider& in) : in_(in), region_(kRegionBytes), slots_(region_) { boot(); }

  void step() {
    const Bytes before_region = region_;
    const Bytes before_active = target_->active;
    switch (in_.ConsumeIntegralInRange<int>(0, 5)) {
      case 0: send(begin_message()); break;
      case 1: send(chunk_message()); break;
      case 2: send(commit_message()); break;
      case 3: send(link::BlobCommitMsg{0xFFFFFFFFu, in_.ConsumeIntegral<std::uint32_t>()}); break;  // which blob runs?
      case 4: receiver_->abandon(); break;
      default: send_malformed(); break;
    }
    check_state();
    if (in_.ConsumeIntegralInRange<int>(0, 7) == 0) power_loss(before_region, before_active);
  }

 private:
  link::BlobBeginMsg begin_message() {
    const std::size_t n = in_.ConsumeIntegralInRange<std::size_t>(0, slots_.capacity() + 8);
    intended_ = in_.ConsumeBytes<std::byte>(n);
    intended_.resize(n, std::byte{0});
    if (in_.ConsumeBool()) seal_blob(intended_);
    link::BlobBeginMsg m;
    m.total_length = in_.ConsumeBool() ? static_cast<std::uint32_t>(n) : in_.ConsumeIntegral<std::uint32_t>();
    m.blob_crc = in_.ConsumeBool() ? crc32(std::span<const std::byte>(intended_)) : in_.ConsumeIntegral<std::uint32_t>();
    return m;
  }

  // Chunk data is kept in chunk_data_ (the message points at it).
  link::BlobChunkMsg chunk_message() {
    link::BlobChunkMsg m;
    m.offset = in_.ConsumeBool() ? next_offset_ : in_.ConsumeIntegralInRange<std::uint32_t>(0, kRegionBytes);
    const std::size_t n = in_.ConsumeIntegralInRange<std::size_t>(1, 48);
    if (in_.ConsumeBool() && m.offset < intended_.size()) {
      const std::size_t k = std::min(n, intended_.size() - m.offset);
      chunk_data_.assign(intended_.begin() + m.offset, intended_.begin() + m.offset + k);
    } else {
      chunk_data_ = in_.ConsumeBytes<std::byte>(n);
      if (chunk_data_.empty()) chunk_data_.push_back(std::byte{0});
    }
    m.data = chunk_data_;
    m.chunk_crc = in_.ConsumeBool() ? crc32(m.data) : in_.ConsumeIntegral<std::uint32_t>();
    return m;
  }

  link::BlobCommitMsg commit_message() {
    if (in_.ConsumeBool()) return link::BlobCommitMsg{0, 0};  // ROLLBACK
    link::BlobCommitMsg m;
    m.total_length = in_.ConsumeBool() ? static_cast<std::uint32_t>(intended_.size()) : in_.ConsumeIntegral<std::uint32_t>();
    m.blob_crc = in_.ConsumeBool() ? crc32(std::span<const std::byte>(intended_)) : in_.ConsumeIntegral<std::uint32_t>();
    return m;
  }

  void send_malformed() {
    Frame f(link::BlobCommitMsg{}, ++sequence_);
    static constexpr link::MsgType kTypes[] = {link::MsgType::blob_begin, link::MsgType::blob_chunk,
                                               link::MsgType::blob_commit, link::MsgType::heartbeat};
    f.raw.header.type = kTypes[in_.ConsumeIntegralInRange<int>(0, 3)];
    const Bytes payload = in_.ConsumeBytes<std::byte>(in_.ConsumeIntegralInRange<std::size_t>(0, 40));
    std::copy(payload.begin(), payload.end(), f.storage.begin());
    f.raw.payload = std::span<const std::byte>(f.storage.data(), payload.size());
    answer_and_check(f.raw);
  }

  template <class M>
  void send(const M& m) {
    Frame f(m, ++sequence_);
    if (f.raw.payload.empty()) return;  // a message its writer refuses (an empty chunk) never reaches the wire
    answer_and_check(f.raw);
  }

  void answer_and_check(const link::RawFrame& f) {
    const Bytes active_before = target_->active;
    const int activations_before = target_->activations;
    const int keep_before = receiver_->rollback_target();
    const Bytes keep_bytes = blob_of(keep_before);
    const deploy::DeployReply r = receiver_->on_frame(f);
    require(r.acked_type == f.header.type && r.acked_sequence == f.header.sequence);
    const bool switched = f.header.type == link::MsgType::blob_commit && r.reason == NackReason::none;
    if (!switched) require(target_->active == active_before && target_->activations == activations_before);
    if (!switched) require(receiver_->rollback_target() == keep_before && blob_of(keep_before) == keep_bytes);
    if (f.header.type == link::MsgType::blob_commit) {
      require(r.detail == deploy::blob_identity(target_->active));
      link::BlobCommitMsg m;
      if (switched && link::decode_message(f, m) == link::DecodeStatus::ok && !link::is_rollback(m.total_length, m.blob_crc))
        require(target_->active.size() == m.total_length && crc32(std::span<const std::byte>(target_->active)) == m.blob_crc);
    }
    if (f.header.type == link::MsgType::blob_chunk && r.reason == NackReason::none) next_offset_ = r.detail;
    if (f.header.type == link::MsgType::blob_begin && r.reason == NackReason::none) next_offset_ = 0;
  }

  Bytes blob_of(int slot) const {
    const std::span<const std::byte> b = slot >= 0 ? slots_.slot(slot) : target_->builtin();
    return Bytes(b.begin(), b.end());
  }

  void check_state() const {
    for (int i = 0; i < slots_.slot_count(); ++i) {
      const std::span<const std::byte> b = slots_.slot(i);
      if (!b.empty()) require(stand_in_check(b) == NackReason::none);
    }
    const int running = receiver_->running_slot();
    const std::span<const std::byte> stored = running >= 0 ? slots_.slot(running) : target_->builtin();
    require(std::equal(stored.begin(), stored.end(), target_->active.begin(), target_->active.end()));
    require(deploy::select_boot_slot(slots_, [](std::span<const std::byte> b) {
              return stand_in_check(b) == NackReason::none;
            }) == running);
  }

  // The power goes during the last operation (its writes kept up to a byte) or after it.
  void power_loss(const Bytes& before_region, const Bytes& before_active) {
    const Bytes after_active = target_->active;
    const bool torn = in_.ConsumeBool();
    if (torn) {
      const std::size_t cut = in_.ConsumeIntegralInRange<std::size_t>(0, kRegionBytes);
      std::copy(before_region.begin() + static_cast<std::ptrdiff_t>(cut), before_region.end(),
                region_.begin() + static_cast<std::ptrdiff_t>(cut));
    }
    boot();
    if (torn)
      require(target_->active == before_active || target_->active == after_active);
    else
      require(target_->active == after_active);
    check_state();
  }

  void boot() {
    target_.emplace();
    const int slot = deploy::select_boot_slot(slots_, [](std::span<const std::byte> b) {
      return stand_in_check(b) == NackReason::none;
    });
    if (slot >= 0) target_->activate(slots_.slot(slot));
    receiver_.emplace(slots_, *target_, slot);
    next_offset_ = 0;
  }

  FuzzedDataProvider& in_;
  Bytes region_;
  deploy::BlobSlots slots_;
  std::optional<StandInTarget> target_;
  std::optional<Receiver> receiver_;
  Bytes intended_, chunk_data_;
  std::uint32_t next_offset_ = 0;
  std::uint16_t sequence_ = 0;
};

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  FuzzedDataProvider in(data, size);
  Harness h(in);
  while (in.remaining_bytes() > 0) h.step();
  return 0;
}
