#pragma once
// A monotonic tick clock. Ticks are microseconds in a wrapping 32-bit
// counter; compare them only through imbrt::elapsed_ticks / tick_reached.
#include <concepts>

#include "core/base/tick.hpp"

namespace imbrt::hal {

template <class C>
concept MonotonicClock = requires(C& c) {
  { c.now() } -> std::same_as<Tick>;
};

}  // namespace imbrt::hal
