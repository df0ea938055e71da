#include "tools/blob/crc32.hpp"

#include "core/blob/crc32.hpp"

namespace imb {
// One CRC for writer and reader: the host encoder uses core's table, so the
// two sides cannot disagree about what a valid trailer is.
std::uint32_t crc32_ieee(std::span<const std::uint8_t> bytes) {
  return imbrt::crc32(std::as_bytes(bytes));
}
}  // namespace imb
