#pragma once
// Blob storage: a fixed number of slots (e.g. flash sectors A/B), each a
// read-only byte view. The runtime parses and validates what it reads
// (imbrt::parse_blob), so a torn or stale slot is refused, never trusted.
#include <concepts>
#include <cstddef>
#include <span>

namespace imbrt::hal {

template <class S>
concept BlobStorage = requires(const S& s, int slot) {
  { s.slot_count() } -> std::convertible_to<int>;
  { s.slot(slot) } -> std::same_as<std::span<const std::byte>>;  // empty if the slot is blank
};

}  // namespace imbrt::hal
