#pragma once
// TOML overrides of the control configuration (docs/runtime.md), for any
// plant: the per-channel thresholds are sized and named by the profile's
// channels. The TOML reading is plant-independent (runtime_overrides.cpp);
// this header binds it to a ControlConfigT<P>.
#include <cstdint>
#include <span>
#include <string>

#include "core/control/control_config.hpp"
#include "core/plants/plant_profile.hpp"
#include "targets/fault_host/scenario.hpp"

namespace imb::campaign {

// The overridable fields of one ControlConfigT<P>, by reference.
struct OverrideTargets {
  std::uint32_t period_ticks;
  imbrt::FailsafeConfig& failsafe;
  std::uint32_t& max_age_ticks;
  std::uint16_t& frozen_samples;
  float& residual_growth;
  float& drift_decay;
  float& actuator_max_delta;
  float& brake_gain;
  float &isolation_slack, &isolation_level, &isolation_cap, &isolation_offset_gain, &isolation_learn_level;
  std::span<float> guard_abs, recovery_abs, residual_abs, drift_abs, max_step, range_abs;
  fault::ChannelNames channels;
};

// Applies the file's keys to `t`; throws std::runtime_error naming the file and key.
void apply_runtime_overrides(const std::string& path, const OverrideTargets& t);

// Applies a TOML file of runtime overrides (docs/runtime.md) to `cfg`.
template <imbrt::PlantProfile P>
[[gnu::noinline]] imbrt::ControlConfigT<P> load_runtime_overrides(const std::string& path, imbrt::ControlConfigT<P> cfg) {
  apply_runtime_overrides(
      path, OverrideTargets{cfg.period_ticks, cfg.failsafe, cfg.validator.max_age_ticks,
                            cfg.validator.frozen_samples, cfg.validator.residual_growth, cfg.validator.drift_decay,
                            cfg.actuator.max_delta, cfg.brake_gain, cfg.isolation.cusum_slack,
                            cfg.isolation.suspect_level, cfg.isolation.cusum_cap, cfg.isolation.offset_gain,
                            cfg.isolation.learn_level, cfg.envelope.guard_abs,
                            cfg.envelope.recovery_abs, cfg.validator.residual_abs, cfg.validator.drift_abs,
                            cfg.validator.max_step, cfg.validator.range_abs, fault::channel_names_of<P>()});
  return cfg;
}

}  // namespace imb::campaign
