#pragma once
// Monotonic tick arithmetic that survives wrap-around. A 32-bit microsecond
// counter wraps every ~71.6 minutes; comparing absolute ticks would then go
// wrong (ArduPilot #14058), so every comparison here is on elapsed ticks,
// computed in modular arithmetic.
#include <cstdint>

namespace imbrt {

using Tick = std::uint32_t;

// Ticks from `since` to `now`, correct across one wrap of the counter.
constexpr std::uint32_t elapsed_ticks(Tick now, Tick since) {
  return static_cast<std::uint32_t>(now - since);
}

// True once `now` has reached or passed `deadline` (deadline less than half
// the counter range ahead or behind).
constexpr bool tick_reached(Tick now, Tick deadline) {
  return static_cast<std::int32_t>(static_cast<std::uint32_t>(now - deadline)) >= 0;
}

// Sequence numbers wrap the same way: `a` is newer than `b` when the
// modular difference is positive.
constexpr bool sequence_newer(std::uint32_t a, std::uint32_t b) {
  return static_cast<std::int32_t>(static_cast<std::uint32_t>(a - b)) > 0;
}

}  // namespace imbrt
