#pragma once
// COBS (Consistent Overhead Byte Stuffing): the encoded bytes contain no 0x00,
// so 0x00 delimits frames (docs/link-protocol.md, section 1). The encoder
// works on a whole frame; decoding is byte at a time (CobsDecoder), so a
// receiver needs no second buffer and does O(1) work per byte.
#include <cstddef>
#include <cstdint>
#include <span>

namespace imbrt::link {

// The most bytes a frame of `frame_bytes` encodes to, delimiter included:
// one code byte per 254 data bytes and one for the last block.
constexpr std::size_t max_encoded_bytes(std::size_t frame_bytes) { return frame_bytes + frame_bytes / 254 + 2; }

// Encodes `in` into `out` followed by the 0x00 delimiter. Returns the bytes
// written; 0 (and nothing written) if `out` is shorter than max_encoded_bytes.
inline std::size_t cobs_encode(std::span<const std::byte> in, std::span<std::byte> out) {
  if (out.size() < max_encoded_bytes(in.size())) return 0;
  std::size_t code_at = 0;  // where the current block's code byte goes
  std::size_t w = 1;
  std::uint8_t code = 1;
  for (const std::byte b : in) {
    if (b != std::byte{0}) {
      out[w++] = b;
      ++code;
    }
    if (b == std::byte{0} || code == 0xFF) {
      out[code_at] = static_cast<std::byte>(code);
      code_at = w++;
      code = 1;
    }
  }
  out[code_at] = static_cast<std::byte>(code);
  out[w++] = std::byte{0};
  return w;
}

// One step of the decoder: what the byte was.
enum class CobsStep : std::uint8_t {
  code,      // a code byte (it may have released a pending zero: see `emitted`)
  data,      // a data byte: `emitted` holds it
  end,       // the delimiter closed a well-formed frame
  bad_end,   // the delimiter arrived inside a block
  empty,     // a delimiter with nothing before it
};

class CobsDecoder {
 public:
  struct Result {
    CobsStep step = CobsStep::code;
    bool has_byte = false;  // one decoded byte is available in `byte`
    std::byte byte{};
  };

  Result push(std::byte b) {
    Result r;
    if (b == std::byte{0}) {
      r.step = !seen_ ? CobsStep::empty : (left_ > 0 ? CobsStep::bad_end : CobsStep::end);
      *this = CobsDecoder{};
      return r;
    }
    seen_ = true;
    if (left_ == 0) {  // a code byte starts the next block
      if (pending_zero_) {
        r.has_byte = true;
        r.byte = std::byte{0};
      }
      code_ = static_cast<std::uint8_t>(b);
      left_ = static_cast<std::uint8_t>(code_ - 1);
      pending_zero_ = left_ == 0 && code_ != 0xFF;
      r.step = CobsStep::code;
      return r;
    }
    r.step = CobsStep::data;
    r.has_byte = true;
    r.byte = b;
    if (--left_ == 0) pending_zero_ = code_ != 0xFF;
    return r;
  }

 private:
  std::uint8_t code_ = 0;
  std::uint8_t left_ = 0;      // data bytes still due in this block
  bool pending_zero_ = false;  // the block ended; a zero follows if another block does
  bool seen_ = false;
};

}  // namespace imbrt::link
