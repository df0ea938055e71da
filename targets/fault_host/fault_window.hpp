#pragma once
// When a scheduled fault is active: from step `first`, for `length` steps,
// repeating every `every` steps (0 = once). length 0 = never; a negative
// length = until the end of the episode.
#include <cstdint>

namespace imb::fault {

struct FaultWindow {
  std::int64_t first = 0;
  std::int64_t length = 0;
  std::int64_t every = 0;

  bool active(std::int64_t step) const {
    if (length == 0 || step < first) return false;
    if (length < 0) return true;
    const std::int64_t since = step - first;
    if (every <= 0) return since < length;
    return since % every < length;
  }
  bool enabled() const { return length != 0; }
};

}  // namespace imb::fault
