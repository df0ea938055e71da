#pragma once
// SHA-256 (FIPS 180-4) of a file's bytes, for provenance: which exact model
// file a blob was built from (`imb blob import`). An identity, not a
// signature: nothing here is secret or verified against an attacker.
#include <array>
#include <cstdint>
#include <span>
#include <string>

namespace imb {

std::array<std::uint8_t, 32> sha256(std::span<const std::uint8_t> bytes);

// Lower-case hex, 64 characters.
std::string sha256_hex(std::span<const std::uint8_t> bytes);

}  // namespace imb
