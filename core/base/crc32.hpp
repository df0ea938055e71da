#pragma once
// CRC-32 (IEEE 802.3): reflected polynomial 0xEDB88320, initial value and
// final XOR 0xFFFFFFFF; check value of "123456789" is 0xCBF43926. Byte-wise
// table (1 KiB, built at compile time).
#include <array>
#include <cstddef>
#include <cstdint>
#include <span>

namespace imbrt {

namespace detail {
constexpr std::array<std::uint32_t, 256> make_crc32_table() {
  std::array<std::uint32_t, 256> table{};
  for (std::uint32_t n = 0; n < 256; ++n) {
    std::uint32_t c = n;
    for (int k = 0; k < 8; ++k) c = (c & 1u) ? (0xEDB88320u ^ (c >> 1)) : (c >> 1);
    table[n] = c;
  }
  return table;
}
inline constexpr std::array<std::uint32_t, 256> kCrc32Table = make_crc32_table();
}  // namespace detail

// Incremental form: start with crc = 0, feed chunks, the result is the CRC.
constexpr std::uint32_t crc32_update(std::uint32_t crc, std::span<const std::byte> data) {
  std::uint32_t c = ~crc;
  for (std::byte b : data) c = detail::kCrc32Table[(c ^ static_cast<std::uint32_t>(b)) & 0xFFu] ^ (c >> 8);
  return ~c;
}

constexpr std::uint32_t crc32(std::span<const std::byte> data) { return crc32_update(0, data); }

}  // namespace imbrt
