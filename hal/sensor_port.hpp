#pragma once
// A sensor port delivers at most one sample per control period: the value in
// physical units, whether anything arrived, its sequence number and the tick
// at which it was taken (the runtime judges freshness, not the port).
// Sample is the plant's SensorSampleT (core/control/sample.hpp).
#include <concepts>

namespace imbrt::hal {

template <class P, class Sample>
concept SensorPort = requires(P& p, Sample& out) {
  { p.read(out) } -> std::same_as<void>;
};

}  // namespace imbrt::hal
