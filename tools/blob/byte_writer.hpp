#pragma once
// Appends little-endian fields to a byte vector, independent of host
// endianness (the blob format fixes little-endian, no padding).
#include <bit>
#include <cstdint>
#include <string_view>
#include <vector>

namespace imb {

class ByteWriter {
 public:
  explicit ByteWriter(std::vector<std::uint8_t>& out) : out_(out) {}
  void u8(std::uint8_t v) { out_.push_back(v); }
  void i8(std::int8_t v) { out_.push_back(static_cast<std::uint8_t>(v)); }
  void u16(std::uint16_t v) { le(v, 2); }
  void i16(std::int16_t v) { le(static_cast<std::uint16_t>(v), 2); }
  void u32(std::uint32_t v) { le(v, 4); }
  void i32(std::int32_t v) { le(static_cast<std::uint32_t>(v), 4); }
  void f32(float v) { le(std::bit_cast<std::uint32_t>(v), 4); }
  void zeros(std::size_t n) { out_.insert(out_.end(), n, 0); }
  // Fixed-size NUL-padded text field; the caller has checked the length.
  void text(std::string_view s, std::size_t field_size) {
    for (char c : s) out_.push_back(static_cast<std::uint8_t>(c));
    zeros(field_size - s.size());
  }
  std::size_t size() const { return out_.size(); }
  void patch_u32(std::size_t at, std::uint32_t v) {
    for (int i = 0; i < 4; ++i) out_[at + i] = static_cast<std::uint8_t>(v >> (8 * i));
  }

 private:
  void le(std::uint32_t v, int n) {
    for (int i = 0; i < n; ++i) out_.push_back(static_cast<std::uint8_t>(v >> (8 * i)));
  }
  std::vector<std::uint8_t>& out_;
};

}  // namespace imb
