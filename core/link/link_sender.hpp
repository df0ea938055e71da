#pragma once
// A link endpoint's send side: numbers its frames within the session, seals
// them with the CRC-32 and COBS-encodes them between two delimiters
// (docs/link-protocol.md, sections 1–3).
#include <array>
#include <cstddef>
#include <cstdint>
#include <span>

#include "core/base/crc32.hpp"
#include "core/link/cobs.hpp"
#include "core/link/link_format.hpp"
#include "core/base/byte_io.hpp"

namespace imbrt::link {

// Header + payload + CRC into `out` (at least payload.size() + kMinFrameBytes
// bytes). Returns the frame's size, 0 if it does not fit or is too long.
inline std::size_t seal_frame(const FrameHeader& h, std::span<const std::byte> payload, std::span<std::byte> out) {
  const std::size_t n = kHeaderBytes + payload.size() + kCrcBytes;
  if (n > kMaxFrameBytes || out.size() < n) return 0;
  le::put_u8(out, 0, h.version);
  le::put_u8(out, 1, static_cast<std::uint8_t>(h.type));
  le::put_u16(out, 2, h.sequence);
  le::put_u32(out, 4, h.session);
  for (std::size_t i = 0; i < payload.size(); ++i) out[kHeaderBytes + i] = payload[i];
  le::put_u32(out, n - kCrcBytes, crc32(out.first(n - kCrcBytes)));
  return n;
}

using EncodedFrame = std::array<std::byte, kMaxEncodedBytes>;

class LinkSender {
 public:
  // Starts numbering a session's frames from 0 (0: the device's announcement).
  void start(std::uint32_t session) {
    session_ = session;
    next_ = 0;
  }

  // Encodes one frame of `type` into `out`; returns the bytes to send, 0 if
  // the payload is too long (nothing is numbered then).
  std::size_t encode(MsgType type, std::span<const std::byte> payload, EncodedFrame& out) {
    std::array<std::byte, kMaxFrameBytes> frame{};
    const std::size_t n = seal_frame(FrameHeader{kProtocolVersion, type, next_, session_}, payload, frame);
    if (n == 0) return 0;
    ++next_;
    out[0] = std::byte{0};  // the leading delimiter
    return 1 + cobs_encode(std::span<const std::byte>(frame.data(), n), std::span<std::byte>(out).subspan(1));
  }

  std::uint32_t session() const { return session_; }
  std::uint16_t next_sequence() const { return next_; }

 private:
  std::uint32_t session_ = 0;
  std::uint16_t next_ = 0;
};

}  // namespace imbrt::link
