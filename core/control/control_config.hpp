#pragma once
// Configuration of one control step. The comparison strategies of the fault
// campaign are presets of this one configuration (tools/campaign/strategy.hpp),
// not copies of the step.
#include <cstdint>

#include "core/control/actuator_stage.hpp"
#include "core/control/channel_isolation.hpp"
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

// At rest (a hold may begin, failsafe.hpp): the estimate inside the plant's
// rest box and |last command| ≤ its rest command; plant facts, not tuning, so
// they stay out of the (copied) configuration. A plant without `kRestAbs` is
// never at rest.
template <class Plant>
constexpr typename Plant::State rest_box() {
  if constexpr (requires { Plant::kRestAbs; }) {
    return Plant::kRestAbs;
  } else {
    return typename Plant::State{};  // |s − eq| ≤ 0 never holds in practice
  }
}
template <class Plant>
constexpr float rest_command_of() {
  if constexpr (requires { Plant::kRestCommandAbs; }) {
    return Plant::kRestCommandAbs;
  } else {
    return -1.0f;  // |command| ≤ −1 never holds
  }
}

// Boxes around the plant's equilibrium, |component| ≤ bound; the defaults
// are the plant profile's.
template <class Plant>
struct EnvelopeConfigT {
  typename Plant::State guard_abs = Plant::kGuardAbs;        // leave it → fallback (performance guard)
  typename Plant::State recovery_abs = Plant::kRecoveryAbs;  // back inside → the actor may resume
  typename Plant::State limit_abs = Plant::kLimitAbs;        // the plant's own limits → safe stop
};

template <class Plant>
struct ControlConfigT {
  std::uint32_t period_ticks = Plant::kControlPeriodUs;  // microsecond ticks
  ValidatorConfigT<Plant> validator{};
  IsolationConfigT<Plant> isolation{};  // per-channel fault isolation (channel_isolation.hpp)
  MissingPolicy missing = MissingPolicy::predict;
  bool failsafe_enabled = true;
  // Latency: a sample stamped whole periods ago is propagated to now through
  // the VE with the actions applied since (up to Plant::kMaxLagPeriods;
  // older is stale), and validated and used as that propagated state.
  bool compensate_latency = true;
  FailsafeConfig failsafe = failsafe_defaults(Plant::kControlPeriodUs);
  EnvelopeConfigT<Plant> envelope{};
  ActuatorConfig actuator{};
  float brake_gain = 0.5f;  // safe stop: command = −brake_gain · estimate[Plant::kBrakeIndex]
  // Bumpless transfer: switching between actor and fallback blends the two
  // commands over this many periods (both run every cycle anyway), so a
  // handover on a dead-reckoned state does not kick the plant. 1 = switch at once.
  std::uint16_t handover_steps = 10;
};

}  // namespace imbrt
