#pragma once
// The device end of a deploy (docs/link-protocol.md §9, whose state machine
// this is). Three slots (blob_slots.hpp); two are protected: the running
// slot, and the rollback target (the slot a boot would pick were the
// running one revoked). BLOB_BEGIN picks the third — the staging slot — and
// blanks its header; BLOB_CHUNKs fill it in order; BLOB_COMMIT checks length
// and whole CRC, then verifies the staged image (verify(): its signature,
// key, plant and security version — core/signature/verify_image.hpp — then
// Target::check: shapes, number type, plant id, configuration) and only then
// writes the slot's header, the one write that commits (with the image's
// security version and the new stored minimum), and switches the running
// networks (Target::activate). A slot counts (boot, rollback target) only if
// it passes the same verification; a ROLLBACK to a blob below the stored
// minimum security version is refused (old_version; docs/link-protocol.md §9). Every frame is
// answered with one ACK or NACK; nothing but the staging slot is written
// before that header, so a NACK or a power loss at any write leaves the
// running blob and the rollback target as they were.
// ROLLBACK (a BLOB_COMMIT of length 0, CRC 0) revokes the running slot (its
// header, one write) and switches to the rollback target, or to the built-in
// blob. A QUERY (BLOB_COMMIT of length 0xFFFFFFFF) is NACKed with the running
// blob's identity in `detail`: bad_offset, or busy inside a transfer; a
// ROLLBACK inside a transfer is NACKed busy too, and the transfer stays open.
// Every answer to a BLOB_COMMIT, ACK or NACK, names the blob running after it.
// The switch happens inside the poll loop while a frame is handled, so it
// always falls between two control periods (LinkDevice serves a period whole
// on its HEARTBEAT).
#include <cstddef>
#include <cstdint>
#include <span>

#include "core/base/byte_io.hpp"
#include "core/base/crc32.hpp"
#include "core/link/frame_decoder.hpp"
#include "core/link/messages.hpp"
#include "core/signature/verify_image.hpp"
#include "targets/mps2/blob_slots.hpp"

namespace imbrt::deploy {

// A blob's identity in ACKs: its CRC-32 trailer (the CRC of all bytes before
// it, docs/blob-format.md). The CRC-32 of a whole valid blob says nothing:
// it is always the CRC-32 residue 0x2144DF1C.
inline std::uint32_t blob_identity(std::span<const std::byte> blob) {
  return blob.size() >= 4 ? le::u32(blob, blob.size() - 4) : 0;
}

// One answer: an ACK when reason is none, else a NACK.
struct DeployReply {
  link::MsgType acked_type = link::MsgType::blob_begin;
  link::NackReason reason = link::NackReason::none;
  std::uint16_t acked_sequence = 0;
  std::uint32_t detail = 0;  // chunks: the next expected offset; commit/rollback: blob_identity of the running blob, ACK or NACK
};

// What the firmware trusts: the key built into it (none: signed images are
// refused wrong_key) and whether it is a development firmware (unsigned
// images accepted, as security version 0).
struct DeployTrust {
  const signature::PublicKey* key = nullptr;
  bool development = true;
};

constexpr link::NackReason nack_for(signature::Verdict v) {
  using signature::Verdict;
  switch (v) {
    case Verdict::ok: return link::NackReason::none;
    case Verdict::unsigned_refused: return link::NackReason::unsigned_refused;
    case Verdict::truncated: return link::NackReason::truncated;
    case Verdict::bad_manifest: return link::NackReason::bad_manifest;
    case Verdict::wrong_key: return link::NackReason::wrong_key;
    case Verdict::bad_signature: return link::NackReason::bad_signature;
    case Verdict::wrong_plant: return link::NackReason::bad_plant;
    case Verdict::wrong_abi: return link::NackReason::unsupported;
    case Verdict::old_version: return link::NackReason::old_version;
  }
  return link::NackReason::unsupported;
}

// Target: `link::NackReason check(std::span<const std::byte>)` (none = valid),
// `void activate(std::span<const std::byte>)` (only after check said none),
// `std::span<const std::byte> builtin()`. Slots: BlobSlotsT<Flash>.
template <class Target, class Slots = BlobSlots>
class DeployReceiver {
 public:
  // A development firmware without a key (host tests of unsigned deploys).
  DeployReceiver(Slots& slots, Target& target, int running_slot)
      : slots_(slots), target_(target), running_(running_slot) {}
  DeployReceiver(Slots& slots, Target& target, DeployTrust trust, int running_slot)
      : slots_(slots), target_(target), trust_(trust), running_(running_slot) {}
  // Power-on: runs the slot a boot picks (the newest that counts), else the built-in blob.
  DeployReceiver(Slots& slots, Target& target, DeployTrust trust)
      : slots_(slots), target_(target), trust_(trust), running_(-1) {
    running_ = select_boot_slot(slots_, [&](std::span<const std::byte> b) { return valid(b); });
    if (running_ >= 0) target_.activate(running_blob());
  }

  // The session ended: a transfer in progress is interrupted (its slot stays blank).
  void abandon() { receiving_ = false; }

  DeployReply on_frame(const link::RawFrame& f) {
    DeployReply r{f.header.type, link::NackReason::none, f.header.sequence, 0};
    switch (f.header.type) {
      case link::MsgType::blob_begin: begin(f, r); break;
      case link::MsgType::blob_chunk: chunk(f, r); break;
      case link::MsgType::blob_commit: commit(f, r); break;
      default: r.reason = link::NackReason::unsupported;
    }
    return r;
  }

  int running_slot() const { return running_; }  // -1: the built-in blob
  // The running blob (a slot's image without its manifest).
  std::span<const std::byte> running_blob() const {
    return running_ >= 0 ? signature::image_blob(slots_.slot(running_)) : target_.builtin();
  }
  // The stored minimum security version (blob_slots.hpp).
  std::uint32_t security_floor() const { return slots_.security_floor(); }
  // How an image would fare at a commit now: none, or the NACK reason.
  link::NackReason verify(std::span<const std::byte> image) const { return inspect(image).reason; }
  std::uint32_t switches() const { return switches_; }
  bool receiving() const { return receiving_; }

  // The slot a ROLLBACK would switch to (-1: the built-in blob).
  int rollback_target() const {
    return running_ < 0 ? -1 : select_boot_slot(slots_, [&](std::span<const std::byte> b) { return valid(b); }, running_);
  }

  // The slot a BLOB_BEGIN stages into: neither running nor the rollback
  // target; of those a blank one, else one that cannot boot (revoked, torn,
  // invalid), else the oldest generation.
  int staging_slot() const {
    const int keep = rollback_target();
    // While the built-in blob runs, no protected slot need hold the stored
    // minimum: keep the one that does (a running slot always holds it).
    int floor_holder = -1;
    if (running_ < 0) slots_.security_floor(&floor_holder);
    int best = -1, best_rank = 3;
    std::uint32_t best_generation = 0;
    for (int i = 0; i < slots_.slot_count(); ++i) {
      if (i == running_ || i == keep || i == floor_holder) continue;
      SlotHeader h;
      const bool intact = slots_.header(i, h);
      const bool bootable = intact && !slots_.slot(i).empty() && valid(slots_.slot(i));
      const int rank = !intact ? 0 : !bootable ? 1 : 2;
      if (rank < best_rank || (rank == best_rank && rank == 2 && h.generation < best_generation)) {
        best = i;
        best_rank = rank;
        best_generation = h.generation;
      }
    }
    return best;  // never -1: three slots, at most two protected
  }

 private:
  struct Inspection {
    link::NackReason reason = link::NackReason::none;
    std::uint32_t security_version = 0;
  };
  // The whole verification of an image: signature and trust, then the target's check of its blob.
  Inspection inspect(std::span<const std::byte> image) const {
    const signature::TrustPolicy policy{trust_.key, trust_.development, slots_.security_floor()};
    const signature::ImageCheck c = signature::check_image(image, policy);
    if (c.verdict != signature::Verdict::ok) return {nack_for(c.verdict), c.security_version};
    return {target_.check(c.blob), c.security_version};
  }
  bool valid(std::span<const std::byte> b) const { return !b.empty() && verify(b) == link::NackReason::none; }

  void begin(const link::RawFrame& f, DeployReply& r) {
    link::BlobBeginMsg m;
    receiving_ = false;  // a BLOB_BEGIN restarts (its ACK may have been lost)
    if (link::decode_message(f, m) != link::DecodeStatus::ok) return refuse(r, link::NackReason::unsupported);
    if (m.total_length == 0 || m.total_length > slots_.capacity()) return refuse(r, link::NackReason::too_large);
    const int staging = staging_slot();
    if (slots_.newest_generation(staging) == SlotHeader::kMaxGeneration)
      return refuse(r, link::NackReason::generation_exhausted);  // nothing erased: no newer number to commit with
    slot_ = staging;
    slots_.erase(slot_);
    total_ = m.total_length;
    crc_ = m.blob_crc;
    next_ = 0;
    receiving_ = true;
  }

  void chunk(const link::RawFrame& f, DeployReply& r) {
    link::BlobChunkMsg m;
    if (!receiving_) return refuse(r, link::NackReason::bad_offset);  // detail 0: no transfer to resume
    r.detail = next_;
    if (link::decode_message(f, m) != link::DecodeStatus::ok) return refuse(r, link::NackReason::bad_offset);
    if (m.data.empty()) return refuse(r, link::NackReason::empty_chunk);
    if (crc32(m.data) != m.chunk_crc) return refuse(r, link::NackReason::bad_chunk_crc);
    const std::uint64_t end = std::uint64_t{m.offset} + m.data.size();
    if (end <= next_) return;  // a retransmission of a chunk already written (its ACK was lost)
    if (m.offset != next_ || end > total_) return refuse(r, link::NackReason::bad_offset);
    slots_.write_data(slot_, m.offset, m.data);
    next_ = static_cast<std::uint32_t>(end);
    r.detail = next_;
  }

  void commit(const link::RawFrame& f, DeployReply& r) {
    link::BlobCommitMsg m;
    r.detail = blob_identity(running_blob());  // a refusal: the blob that keeps running
    if (link::decode_message(f, m) != link::DecodeStatus::ok) return refuse(r, link::NackReason::unsupported);
    const bool rollback_asked = link::is_rollback(m.total_length, m.blob_crc);
    if (receiving_ && (rollback_asked || link::is_query(m.total_length))) return refuse(r, link::NackReason::busy);
    if (rollback_asked) return rollback(r);
    if (!receiving_) return refuse(r, link::NackReason::bad_offset);
    receiving_ = false;  // one commit per transfer, whatever its outcome
    if (m.total_length != total_ || next_ < total_) return refuse(r, link::NackReason::truncated);
    const std::span<const std::byte> blob = slots_.data(slot_).first(total_);
    if (m.blob_crc != crc_ || crc32(blob) != crc_) return refuse(r, link::NackReason::bad_blob_crc);
    // The staged image, received whole and intact, before anything commits it.
    const Inspection checked = inspect(blob);
    if (checked.reason != link::NackReason::none) return refuse(r, checked.reason);
    // The commit: one header write. Before it the staging slot is blank; after it, the newest.
    const std::uint32_t floor = slots_.security_floor();
    slots_.write_header(slot_, SlotHeader{slots_.newest_generation(slot_) + 1, total_, crc_, SlotState::committed,
                                          checked.security_version,
                                          checked.security_version > floor ? checked.security_version : floor});
    switch_to(slot_, r);
  }

  void rollback(DeployReply& r) {
    if (running_ < 0) return refuse(r, link::NackReason::no_previous);
    const int to = rollback_target();  // a slot that counts: at or above the stored minimum
    // The built-in blob is security version 0: below a minimum raised by a signed deploy.
    if (to < 0 && slots_.security_floor() > 0) return refuse(r, link::NackReason::old_version);
    SlotHeader h;
    slots_.header(running_, h);
    h.state = SlotState::revoked;
    slots_.write_header(running_, h);
    switch_to(to, r);
  }

  void switch_to(int slot, DeployReply& r) {
    running_ = slot;
    const std::span<const std::byte> blob = running_blob();
    target_.activate(blob);
    ++switches_;
    r.detail = blob_identity(blob);
  }

  static void refuse(DeployReply& r, link::NackReason why) { r.reason = why; }

  Slots& slots_;
  Target& target_;
  DeployTrust trust_{};
  int running_;
  bool receiving_ = false;
  int slot_ = 0;
  std::uint32_t total_ = 0, crc_ = 0, next_ = 0;
  std::uint32_t switches_ = 0;
};

}  // namespace imbrt::deploy
