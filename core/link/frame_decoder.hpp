#pragma once
// The framing half of a link receiver: bytes in, one checked frame out per
// delimiter, or the reason it was dropped (docs/link-protocol.md, sections 1,
// 2 and 7, reasons too_long … bad_direction). Bounded and total: one
// kMaxFrameBytes buffer, O(1) work per byte (a COBS step and a CRC step; the
// CRC runs four bytes behind so that the CRC field itself is not summed), a
// bounded check per delimiter, and every byte sequence ends in one of the
// results below. Sessions and sequence numbers are session_filter.hpp's.
#include <array>
#include <cstddef>
#include <cstdint>
#include <span>

#include "core/base/byte_io.hpp"
#include "core/base/crc32.hpp"
#include "core/link/cobs.hpp"
#include "core/link/link_format.hpp"

namespace imbrt::link {

// A frame that passed the framing checks; `payload` views the decoder's
// buffer and is valid until the next push().
struct RawFrame {
  FrameHeader header{};
  std::span<const std::byte> payload{};
};

// idle: a delimiter with nothing before it (idle fill, or the leading
// delimiter of a frame): not a frame, so neither accepted nor dropped.
enum class FrameStep : std::uint8_t { pending, idle, frame, dropped };

struct FrameResult {
  FrameStep step = FrameStep::pending;
  DropReason reason = DropReason::too_long;  // when dropped
};

class FrameDecoder {
 public:
  // `self` is the receiving side: frames its own role sends are bad_direction.
  explicit FrameDecoder(Role self) : self_(self) {}

  FrameResult push(std::byte b) {
    const CobsDecoder::Result c = cobs_.push(b);
    if (c.has_byte) append(c.byte);
    switch (c.step) {
      case CobsStep::code:
      case CobsStep::data: return {};
      case CobsStep::empty: return {FrameStep::idle, DropReason::too_long};
      case CobsStep::bad_end: return finish(overflow_ ? DropReason::too_long : DropReason::bad_cobs);
      case CobsStep::end: break;
    }
    if (overflow_) return finish(DropReason::too_long);
    if (len_ < kMinFrameBytes) return finish(DropReason::too_short);
    const std::span<const std::byte> f(buf_.data(), len_);
    if (~crc_ != le::u32(f, len_ - kCrcBytes)) return finish(DropReason::bad_crc);
    if (le::u8(f, 0) != kProtocolVersion) return finish(DropReason::bad_version);
    const TypeInfo t = type_info(le::u8(f, 1));
    if (!t.known) return finish(DropReason::unknown_type);
    const std::span<const std::byte> payload = f.subspan(kHeaderBytes, len_ - kMinFrameBytes);
    if (!length_ok(static_cast<MsgType>(le::u8(f, 1)), t, payload)) return finish(DropReason::bad_length);
    if (!sends(peer_of(self_), t) || !hello_role_ok(static_cast<MsgType>(le::u8(f, 1)), payload))
      return finish(DropReason::bad_direction);
    frame_.header = FrameHeader{le::u8(f, 0), static_cast<MsgType>(le::u8(f, 1)), le::u16(f, 2), le::u32(f, 4)};
    frame_.payload = payload;
    reset_frame();
    return {FrameStep::frame, DropReason::too_long};
  }

  const RawFrame& frame() const { return frame_; }
  Role role() const { return self_; }

 private:
  static bool length_ok(MsgType type, const TypeInfo& t, std::span<const std::byte> payload) {
    if (type != MsgType::blob_chunk) return payload.size() == t.payload_bytes;
    if (payload.size() < kChunkHeaderBytes) return false;
    const std::size_t data = le::u16(payload, 4);
    // length 0 is well formed: the deploy receiver answers it (NACK empty_chunk), not the link
    return data <= kMaxChunkData && payload.size() == kChunkHeaderBytes + data;
  }

  // A HELLO's role byte must name its sender.
  bool hello_role_ok(MsgType type, std::span<const std::byte> payload) const {
    return type != MsgType::hello || le::u8(payload, 0) == static_cast<std::uint8_t>(peer_of(self_));
  }

  void append(std::byte b) {
    if (len_ == kMaxFrameBytes) {
      overflow_ = true;
      return;
    }
    buf_[len_] = b;
    if (len_ >= kCrcBytes) {
      const std::byte lagged = buf_[len_ - kCrcBytes];
      crc_ = detail::crc32_step(crc_, lagged);
    }
    ++len_;
  }

  FrameResult finish(DropReason reason) {
    reset_frame();
    return {FrameStep::dropped, reason};
  }

  void reset_frame() {
    len_ = 0;
    overflow_ = false;
    crc_ = 0xFFFFFFFFu;
  }

  Role self_;
  CobsDecoder cobs_{};
  std::array<std::byte, kMaxFrameBytes> buf_{};
  std::size_t len_ = 0;
  bool overflow_ = false;
  std::uint32_t crc_ = 0xFFFFFFFFu;  // CRC register (not yet inverted) over buf_[0, len_ − 4)
  RawFrame frame_{};
};

}  // namespace imbrt::link
