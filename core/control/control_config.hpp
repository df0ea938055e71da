#pragma once
// Configuration of one control step. The comparison strategies of the fault
// campaign are presets of this one configuration (strategy.hpp), not copies
// of the step.
#include <cstdint>

#include "core/control/actuator_stage.hpp"
#include "core/control/failsafe.hpp"
#include "core/control/sample.hpp"
#include "core/control/validator.hpp"

namespace imbrt {

// What the step does with the state while the sample is not good.
enum class MissingPolicy : std::uint8_t {
  predict,      // VE dead reckoning from the last estimate and the last applied action
  hold_last,    // keep the last good measurement as the state
  zero_action,  // command 0 until a good sample arrives
};

// Boxes around the upright equilibrium, |component| ≤ bound. Velocity bounds
// that should not trigger are simply large.
struct EnvelopeConfig {
  StateVector guard_abs{1.8f, 1e6f, 0.15f, 1e6f};    // leave it → fallback (performance guard)
  StateVector recovery_abs{1.0f, 1.0f, 0.05f, 0.5f}; // back inside → the actor may resume
  StateVector limit_abs{2.4f, 1e6f, 0.2095f, 1e6f};  // the plant's own limits → safe stop
};

struct ControlConfig {
  std::uint32_t period_ticks = 20000;  // 20 ms in microsecond ticks
  ValidatorConfig validator{};
  MissingPolicy missing = MissingPolicy::predict;
  bool failsafe_enabled = true;
  FailsafeConfig failsafe{};
  EnvelopeConfig envelope{};
  ActuatorConfig actuator{};
  float brake_gain = 0.5f;  // safe stop: command = −brake_gain · estimated cart velocity
  // Bumpless transfer: switching between actor and fallback blends the two
  // commands over this many periods (both run every cycle anyway), so a
  // handover on a dead-reckoned state does not kick the plant. 1 = switch at once.
  std::uint16_t handover_steps = 10;
};

}  // namespace imbrt
