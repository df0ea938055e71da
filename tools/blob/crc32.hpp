#pragma once
// IEEE 802.3 CRC-32 (reflected 0xEDB88320, init and final XOR 0xFFFFFFFF), as
// the blob trailer uses. The host keeps its own implementation on purpose: an
// encoder that shared the reader's CRC code could not catch a bug in it.
#include <cstdint>
#include <span>

namespace imb {
std::uint32_t crc32_ieee(std::span<const std::uint8_t> bytes);
}  // namespace imb
