#pragma once
// The health record the control step keeps: what a telemetry link reports and
// what the fault campaign reads to count detections. Counters saturate
// instead of wrapping.
#include <array>
#include <cstdint>

#include "core/control/failsafe.hpp"
#include "core/control/validator.hpp"

namespace imbrt {

struct HealthRecord {
  Mode mode = Mode::nominal;
  Verdict last_verdict = Verdict::missing;
  float last_residual = 0;         // max |z − prediction| / bound of the last checked sample
  std::uint32_t steps = 0;
  std::array<std::uint32_t, kVerdictCount> verdicts{};  // samples by verdict (good, missing, each rejection)
  std::array<std::uint32_t, kModeCount> steps_in_mode{};
  std::uint32_t frames_bad = 0;          // CRC failures on the link (reported by the receiver)
  std::uint32_t frames_out_of_order = 0; // duplicates and reordered frames dropped
  std::uint32_t fallback_activations = 0;
  std::uint32_t safe_stop_activations = 0;
  std::uint32_t commands_sanitised = 0;  // non-finite requests stopped at the actuator stage
  std::uint32_t commands_unacknowledged = 0;
  std::uint32_t predictions_invalid = 0; // the VE produced a non-finite state
  std::uint32_t holds = 0;          // outages that began at rest and held the last command
  std::uint32_t steps_holding = 0;
  std::uint32_t channel_isolations = 0;  // steps on which a channel began to be predicted instead of measured
  std::uint32_t channel_steps_predicted = 0;  // channel-steps of accepted samples with the channel predicted
};

constexpr void count_up(std::uint32_t& c) {
  if (c != 0xFFFFFFFFu) ++c;
}
// count_up when `condition` holds, without a branch on it (the control step
// does the same work whatever happened: docs/embedded-cost.md).
constexpr void count_if(std::uint32_t& c, bool condition) {
  c += static_cast<std::uint32_t>(condition & (c != 0xFFFFFFFFu));
}

// c += v, saturating at the counter's maximum, without a branch.
constexpr void add_saturating(std::uint32_t& c, std::uint32_t v) {
  const std::uint32_t sum = c + v;
  c = sum < c ? 0xFFFFFFFFu : sum;
}

}  // namespace imbrt
