#pragma once
// Appends little-endian fields to a byte vector through core's byte_io (the
// blob format fixes little-endian; padding is explicit, pad_to), so encoder and reader share
// one definition of every field's bytes.
#include <cstdint>
#include <span>
#include <vector>

#include "core/base/byte_io.hpp"

namespace imb {

class ByteWriter {
 public:
  explicit ByteWriter(std::vector<std::uint8_t>& out) : out_(out) {}
  void u8(std::uint8_t v) { out_.push_back(v); }
  void i8(std::int8_t v) { out_.push_back(static_cast<std::uint8_t>(v)); }
  void u16(std::uint16_t v) { imbrt::le::put_u16(grow(2), 0, v); }
  void i16(std::int16_t v) { u16(static_cast<std::uint16_t>(v)); }
  void u32(std::uint32_t v) { imbrt::le::put_u32(grow(4), 0, v); }
  void i32(std::int32_t v) { u32(static_cast<std::uint32_t>(v)); }
  void f32(float v) { imbrt::le::put_f32(grow(4), 0, v); }
  // A block filled in place by the caller (fixed-layout headers).
  void bytes(std::span<const std::byte> b) {
    for (std::byte x : b) out_.push_back(static_cast<std::uint8_t>(x));
  }
  // Zero bytes up to the next multiple of `alignment` of the whole output.
  void pad_to(std::size_t alignment) {
    while (out_.size() % alignment != 0) out_.push_back(0);
  }
  std::size_t size() const { return out_.size(); }
  void patch_u32(std::size_t at, std::uint32_t v) { imbrt::le::put_u32(std::as_writable_bytes(std::span(out_)), at, v); }

 private:
  // The n bytes just appended, to be filled.
  std::span<std::byte> grow(std::size_t n) {
    out_.resize(out_.size() + n);
    return std::as_writable_bytes(std::span(out_)).last(n);
  }
  std::vector<std::uint8_t>& out_;
};

}  // namespace imb
