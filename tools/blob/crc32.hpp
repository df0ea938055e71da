#pragma once
// IEEE 802.3 CRC-32 (reflected 0xEDB88320, init and final XOR 0xFFFFFFFF), as
// the blob trailer uses; a thin host wrapper over core's implementation, which
// its own tests pin to the standard check value 0xCBF43926.
#include <cstdint>
#include <span>

namespace imb {
std::uint32_t crc32_ieee(std::span<const std::uint8_t> bytes);
}  // namespace imb
