#pragma once
// What the runtime receives from its sensor path each control period, in
// physical units (float at the HAL boundary, whatever the network scalar).
// Plant is a plant profile (core/plants/<plant>/profile.hpp): kStateDim, State.
#include <array>
#include <cstdint>

#include "core/base/tick.hpp"

namespace imbrt {

template <class Plant>
struct SensorSampleT {
  bool present = false;     // false: nothing arrived this period (or the frame was dropped)
  std::uint32_t sequence = 0;
  Tick stamp = 0;           // tick at which the sensor took the sample
  typename Plant::State value{};
};

}  // namespace imbrt
