#pragma once
// CRC-32 (IEEE 802.3): reflected polynomial 0xEDB88320, initial value and
// final XOR 0xFFFFFFFF; check value of "123456789" is 0xCBF43926. Four bits
// at a time from a 16-entry table (64 bytes, built at compile time): the
// byte-wise 1 KiB table cost a sixteenth of the firmware's 16 KiB flash goal
// (docs/embedded-cost.md), for two lookups a byte instead of one.
#include <array>
#include <cstddef>
#include <cstdint>
#include <span>

namespace imbrt {

namespace detail {
constexpr std::array<std::uint32_t, 16> make_crc32_nibble_table() {
  std::array<std::uint32_t, 16> table{};
  for (std::uint32_t n = 0; n < 16; ++n) {
    std::uint32_t c = n;
    for (int k = 0; k < 4; ++k) c = (c & 1u) ? (0xEDB88320u ^ (c >> 1)) : (c >> 1);
    table[n] = c;
  }
  return table;
}
inline constexpr std::array<std::uint32_t, 16> kCrc32NibbleTable = make_crc32_nibble_table();

// One byte into the running (inverted) register.
constexpr std::uint32_t crc32_step(std::uint32_t c, std::byte b) {
  c ^= static_cast<std::uint32_t>(b);
  c = kCrc32NibbleTable[c & 0xFu] ^ (c >> 4);
  return kCrc32NibbleTable[c & 0xFu] ^ (c >> 4);
}
}  // namespace detail

// Incremental form: start with crc = 0, feed chunks, the result is the CRC.
constexpr std::uint32_t crc32_update(std::uint32_t crc, std::span<const std::byte> data) {
  std::uint32_t c = ~crc;
  for (std::byte b : data) c = detail::crc32_step(c, b);
  return ~c;
}

constexpr std::uint32_t crc32(std::span<const std::byte> data) { return crc32_update(0, data); }

}  // namespace imbrt
