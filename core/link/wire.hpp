#pragma once
// Little-endian field writes into a byte buffer (the reads are imbrt::le in
// core/base/byte_io.hpp). The caller has checked the buffer's size.
#include <bit>
#include <cstddef>
#include <cstdint>
#include <span>

namespace imbrt::link::wire {

inline void put_u8(std::span<std::byte> b, std::size_t at, std::uint8_t v) { b[at] = static_cast<std::byte>(v); }

inline void put_u16(std::span<std::byte> b, std::size_t at, std::uint16_t v) {
  b[at] = static_cast<std::byte>(v & 0xFFu);
  b[at + 1] = static_cast<std::byte>(v >> 8);
}

inline void put_u32(std::span<std::byte> b, std::size_t at, std::uint32_t v) {
  for (std::size_t i = 0; i < 4; ++i) b[at + i] = static_cast<std::byte>((v >> (8 * i)) & 0xFFu);
}

inline void put_f32(std::span<std::byte> b, std::size_t at, float v) { put_u32(b, at, std::bit_cast<std::uint32_t>(v)); }

}  // namespace imbrt::link::wire
