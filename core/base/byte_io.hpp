#pragma once
// Little-endian fields in an unaligned byte buffer, the one reader/writer set
// for the blob, the sensor frame and the host encoder. Neither format gives an
// alignment guarantee, so values are assembled from bytes, never cast, and the
// result is independent of the host's endianness.
#include <bit>
#include <cstddef>
#include <cstdint>
#include <span>

namespace imbrt::le {

inline std::uint8_t u8(std::span<const std::byte> b, std::size_t at) { return static_cast<std::uint8_t>(b[at]); }

inline std::int8_t i8(std::span<const std::byte> b, std::size_t at) { return static_cast<std::int8_t>(u8(b, at)); }

inline std::uint16_t u16(std::span<const std::byte> b, std::size_t at) {
  return static_cast<std::uint16_t>(u8(b, at) | (u8(b, at + 1) << 8));
}

inline std::uint32_t u32(std::span<const std::byte> b, std::size_t at) {
  return std::uint32_t{u8(b, at)} | (std::uint32_t{u8(b, at + 1)} << 8) | (std::uint32_t{u8(b, at + 2)} << 16) |
         (std::uint32_t{u8(b, at + 3)} << 24);
}

inline std::int16_t i16(std::span<const std::byte> b, std::size_t at) { return static_cast<std::int16_t>(u16(b, at)); }

inline std::int32_t i32(std::span<const std::byte> b, std::size_t at) { return static_cast<std::int32_t>(u32(b, at)); }

inline float f32(std::span<const std::byte> b, std::size_t at) { return std::bit_cast<float>(u32(b, at)); }

// Element i of a packed array of 2- or 4-byte values.
inline float f32_at(std::span<const std::byte> b, std::size_t i) { return f32(b, 4 * i); }
inline std::int16_t i16_at(std::span<const std::byte> b, std::size_t i) { return i16(b, 2 * i); }
inline std::int32_t i32_at(std::span<const std::byte> b, std::size_t i) { return i32(b, 4 * i); }

// Writers: store `v` at byte `at`; the caller has sized the buffer.
inline void put_u8(std::span<std::byte> b, std::size_t at, std::uint8_t v) { b[at] = static_cast<std::byte>(v); }

inline void put_u16(std::span<std::byte> b, std::size_t at, std::uint16_t v) {
  for (std::size_t i = 0; i < 2; ++i) b[at + i] = static_cast<std::byte>((v >> (8 * i)) & 0xFFu);
}

inline void put_u32(std::span<std::byte> b, std::size_t at, std::uint32_t v) {
  for (std::size_t i = 0; i < 4; ++i) b[at + i] = static_cast<std::byte>((v >> (8 * i)) & 0xFFu);
}

inline void put_f32(std::span<std::byte> b, std::size_t at, float v) { put_u32(b, at, std::bit_cast<std::uint32_t>(v)); }

}  // namespace imbrt::le
