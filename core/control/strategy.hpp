#pragma once
// The four strategies the fault campaign compares, as presets of one
// ControlConfig: ours and three baselines. The runtime needs only the presets;
// parsing their names is the campaign's (tools/campaign/strategy_names.hpp).
#include <cstdint>

#include "core/control/control_config.hpp"

namespace imbrt {

enum class Strategy : std::uint8_t {
  ve_bridging = 0,  // full validation + VE dead reckoning + failsafe (ours)
  hold_last,        // classic checks; a bad sample is replaced by the last good one
  zero_action,      // classic checks; command 0 while the sample is bad
  no_detection,     // whatever arrives goes to the actor; only the actuator stage sanitises
};
inline constexpr int kStrategyCount = 4;

constexpr const char* to_string(Strategy s) {
  switch (s) {
    case Strategy::ve_bridging: return "ve-bridging";
    case Strategy::hold_last: return "hold-last";
    case Strategy::zero_action: return "zero-action";
    case Strategy::no_detection: return "no-detection";
  }
  return "unknown";
}

// `base` carries the tuned thresholds and horizons; the strategy switches the
// mechanisms on and off.
template <class Plant>
constexpr ControlConfigT<Plant> apply_strategy(ControlConfigT<Plant> base, Strategy s) {
  switch (s) {
    case Strategy::ve_bridging:
      base.validator.enabled = true;
      base.validator.check_residual = true;
      base.isolation.enabled = isolates_channels<Plant>();  // the plant's choice (channel_isolation.hpp)
      base.missing = MissingPolicy::predict;
      base.failsafe_enabled = true;
      // failsafe.hold_at_rest stays as `base` has it (off by default):
      // measured on the default set, the hold cost the Fixed16 blob
      // blackout_050 (100 → 21 %), stuck (99 → 1 %) and combined (100 → 72 %)
      // (docs/failsafe.md, "Hold at rest").
      base.compensate_latency = true;
      break;
    case Strategy::hold_last:
      base.validator.enabled = true;
      base.validator.check_residual = false;
      base.isolation.enabled = false;  // no model to compare against
      base.missing = MissingPolicy::hold_last;
      base.failsafe_enabled = false;
      base.compensate_latency = false;  // no model to propagate with
      break;
    case Strategy::zero_action:
      base.validator.enabled = true;
      base.validator.check_residual = false;
      base.isolation.enabled = false;
      base.missing = MissingPolicy::zero_action;
      base.failsafe_enabled = false;
      base.compensate_latency = false;  // no model to propagate with
      break;
    case Strategy::no_detection:
      base.validator.enabled = false;
      base.validator.check_residual = false;
      base.isolation.enabled = false;
      base.missing = MissingPolicy::hold_last;
      base.failsafe_enabled = false;
      base.compensate_latency = false;  // no model to propagate with
      break;
  }
  return base;
}

}  // namespace imbrt
