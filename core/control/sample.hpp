#pragma once
// What the runtime receives from its sensor path each control period, in
// physical units (float at the HAL boundary, whatever the network scalar).
#include <array>
#include <cstdint>

#include "core/base/tick.hpp"

namespace imbrt {

inline constexpr int kStateDim = 4;  // cart-pole: x, x_dot, theta, theta_dot
using StateVector = std::array<float, kStateDim>;

struct SensorSample {
  bool present = false;     // false: nothing arrived this period (or the frame was dropped)
  std::uint32_t sequence = 0;
  Tick stamp = 0;           // tick at which the sensor took the sample
  StateVector value{};
};

}  // namespace imbrt
