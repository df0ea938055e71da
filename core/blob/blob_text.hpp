#pragma once
// Text fields of a blob (plant_id, provenance): well-formed UTF-8 without
// control characters, then NUL padding to the end of the field. Refusing
// anything else in the reader means no tool (JSON output, terminals, C
// comments) and no firmware log ever has to handle hostile bytes.
#include <cstddef>
#include <cstdint>
#include <span>

namespace imbrt::blob {

// Length (1…4) of the well-formed UTF-8 sequence at s[at], or 0 if there is
// none: no overlong forms, no surrogates (U+D800…U+DFFF), nothing above
// U+10FFFF (Unicode 15, table 3-7).
inline std::size_t utf8_sequence_length(std::span<const std::byte> s, std::size_t at) {
  auto byte = [&](std::size_t k) { return static_cast<std::uint8_t>(s[at + k]); };
  const std::uint8_t b0 = byte(0);
  if (b0 < 0x80) return 1;
  std::size_t len = 0;
  std::uint8_t lo = 0x80, hi = 0xBF;  // allowed range of the second byte
  if (b0 >= 0xC2 && b0 <= 0xDF) {
    len = 2;
  } else if (b0 >= 0xE0 && b0 <= 0xEF) {
    len = 3;
    if (b0 == 0xE0) lo = 0xA0;
    if (b0 == 0xED) hi = 0x9F;
  } else if (b0 >= 0xF0 && b0 <= 0xF4) {
    len = 4;
    if (b0 == 0xF0) lo = 0x90;
    if (b0 == 0xF4) hi = 0x8F;
  } else {
    return 0;  // 0x80…0xC1 (continuation or overlong lead), 0xF5…0xFF
  }
  if (s.size() - at < len) return 0;
  if (byte(1) < lo || byte(1) > hi) return 0;
  for (std::size_t k = 2; k < len; ++k)
    if (byte(k) < 0x80 || byte(k) > 0xBF) return 0;
  return len;
}

// C0 controls (U+0000…U+001F, which includes NUL) and DEL.
constexpr bool is_control(std::uint8_t b) { return b < 0x20 || b == 0x7F; }

// True when `field` is UTF-8 text (at least `min_length` bytes, no control
// characters) followed only by NUL bytes; a field may be full (no NUL).
inline bool text_field_ok(std::span<const std::byte> field, std::size_t min_length) {
  std::size_t at = 0;
  while (at < field.size() && field[at] != std::byte{0}) {
    if (is_control(static_cast<std::uint8_t>(field[at]))) return false;
    const std::size_t len = utf8_sequence_length(field, at);
    if (len == 0) return false;
    at += len;
  }
  if (at < min_length) return false;
  for (std::size_t k = at; k < field.size(); ++k)
    if (field[k] != std::byte{0}) return false;
  return true;
}

}  // namespace imbrt::blob
