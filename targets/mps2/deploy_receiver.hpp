#pragma once
// The device end of a deploy (docs/link-protocol.md, BLOB_*): BLOB_BEGIN
// picks the slot not running and blanks its header, BLOB_CHUNKs fill it in
// order, BLOB_COMMIT checks length and whole CRC, validates the blob fully
// (Target::check: shapes, number type, plant id, configuration) and only
// then commits the slot's header and switches the running networks
// (Target::activate). Every frame is answered with one ACK or NACK; a NACK
// leaves the running blob untouched. ROLLBACK (a BLOB_COMMIT of length 0,
// CRC 0) revokes the running slot and switches to the newest valid one left,
// or to the built-in blob. Every answer to a BLOB_COMMIT, ACK or NACK, names
// the blob running after it (detail), so a BLOB_COMMIT outside a transfer
// (NACK bad_offset) asks the device which blob it runs.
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

// Target: `link::NackReason check(std::span<const std::byte>)` (none = valid),
// `void activate(std::span<const std::byte>)` (only after check said none),
// `std::span<const std::byte> builtin()`.
template <class Target>
class DeployReceiver {
 public:
  DeployReceiver(BlobSlots& slots, Target& target, int running_slot)
      : slots_(slots), target_(target), running_(running_slot) {}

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
  std::span<const std::byte> running_blob() const { return running_ >= 0 ? slots_.slot(running_) : target_.builtin(); }
  std::uint32_t switches() const { return switches_; }

 private:
  void begin(const link::RawFrame& f, DeployReply& r) {
    link::BlobBeginMsg m;
    receiving_ = false;
    if (link::decode_message(f, m) != link::DecodeStatus::ok) return refuse(r, link::NackReason::unsupported);
    if (m.total_length == 0 || m.total_length > slots_.capacity()) return refuse(r, link::NackReason::too_large);
    slot_ = inactive_slot();
    slots_.erase(slot_);
    total_ = m.total_length;
    crc_ = m.blob_crc;
    next_ = 0;
    receiving_ = true;
  }

  void chunk(const link::RawFrame& f, DeployReply& r) {
    link::BlobChunkMsg m;
    if (!receiving_ || link::decode_message(f, m) != link::DecodeStatus::ok) return refuse(r, link::NackReason::bad_offset);
    r.detail = next_;
    if (crc32(m.data) != m.chunk_crc) return refuse(r, link::NackReason::bad_chunk_crc);
    const std::uint64_t end = std::uint64_t{m.offset} + m.data.size();
    if (end <= next_) return;  // a retransmission of a chunk already written (its ACK was lost)
    if (m.offset != next_ || end > total_) return refuse(r, link::NackReason::bad_offset);
    const std::span<std::byte> to = slots_.data(slot_).subspan(m.offset, m.data.size());
    for (std::size_t i = 0; i < m.data.size(); ++i) to[i] = m.data[i];
    next_ = static_cast<std::uint32_t>(end);
    r.detail = next_;
  }

  void commit(const link::RawFrame& f, DeployReply& r) {
    link::BlobCommitMsg m;
    r.detail = blob_identity(running_blob());  // a refusal: the blob that keeps running
    if (link::decode_message(f, m) != link::DecodeStatus::ok) return refuse(r, link::NackReason::unsupported);
    if (link::is_rollback(m.total_length, m.blob_crc)) return rollback(r);
    if (!receiving_) return refuse(r, link::NackReason::bad_offset);
    receiving_ = false;  // one commit per transfer, whatever its outcome
    if (m.total_length != total_ || next_ < total_) return refuse(r, link::NackReason::truncated);
    const std::span<const std::byte> blob = slots_.data(slot_).first(total_);
    if (m.blob_crc != crc_ || crc32(blob) != crc_) return refuse(r, link::NackReason::bad_blob_crc);
    if (const link::NackReason why = target_.check(blob); why != link::NackReason::none) return refuse(r, why);
    slots_.write_header(slot_, SlotHeader{slots_.newest_generation() + 1, total_, crc_, SlotState::committed});
    switch_to(slot_, r);
  }

  void rollback(DeployReply& r) {
    receiving_ = false;
    r.detail = blob_identity(running_blob());
    if (running_ < 0) return refuse(r, link::NackReason::no_previous);
    SlotHeader h;
    slots_.header(running_, h);
    h.state = SlotState::revoked;
    slots_.write_header(running_, h);
    switch_to(select_boot_slot(slots_, [&](std::span<const std::byte> b) {
                return target_.check(b) == link::NackReason::none;
              }),
              r);
  }

  void switch_to(int slot, DeployReply& r) {
    running_ = slot;
    const std::span<const std::byte> blob = running_blob();
    target_.activate(blob);
    ++switches_;
    r.detail = blob_identity(blob);
  }

  // The slot to overwrite: not the running one; running the built-in blob,
  // a blank or revoked slot, else the older one.
  int inactive_slot() const {
    if (running_ >= 0) return 1 - running_;
    SlotHeader a, b;
    const bool a_ok = !slots_.slot(0).empty() && slots_.header(0, a);
    const bool b_ok = !slots_.slot(1).empty() && slots_.header(1, b);
    if (!a_ok) return 0;
    if (!b_ok) return 1;
    return a.generation <= b.generation ? 0 : 1;
  }

  static void refuse(DeployReply& r, link::NackReason why) { r.reason = why; }

  BlobSlots& slots_;
  Target& target_;
  int running_;
  bool receiving_ = false;
  int slot_ = 0;
  std::uint32_t total_ = 0, crc_ = 0, next_ = 0;
  std::uint32_t switches_ = 0;
};

}  // namespace imbrt::deploy
