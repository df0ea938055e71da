#pragma once
// A sensor port delivers at most one sample per control period: the value in
// physical units, whether anything arrived, its sequence number and the tick
// at which it was taken (the runtime judges freshness, not the port).
#include <concepts>

#include "core/control/sample.hpp"

namespace imbrt::hal {

template <class P>
concept SensorPort = requires(P& p, SensorSample& out) {
  { p.read(out) } -> std::same_as<void>;
};

}  // namespace imbrt::hal
