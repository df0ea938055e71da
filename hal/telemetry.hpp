#pragma once
// Telemetry: the runtime publishes its health record and the step's output
// once per period; a target may send, log or drop it, but must not block.
// Output is the plant's StepOutputT (core/control/control_step.hpp).
#include <concepts>

#include "core/control/health.hpp"

namespace imbrt::hal {

template <class T, class Output>
concept Telemetry = requires(T& t, const HealthRecord& h, const Output& o) {
  { t.publish(h, o) } -> std::same_as<void>;
};

}  // namespace imbrt::hal
