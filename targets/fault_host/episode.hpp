#pragma once
// One episode of the fault-injection host target: the cart-pole plant and
// the runtime in lockstep, with the scenario's injectors between them.
// Same networks + config + scenario + seed ⇒ bit-identical result.
#include <array>
#include <cstdint>
#include <vector>

#include "core/plants/cartpole/runtime.hpp"
#include "core/control/control_config.hpp"
#include "core/control/health.hpp"
#include "targets/fault_host/scenario.hpp"

namespace imb::fault {

struct EpisodeOptions {
  std::uint64_t seed = 1;
  int steps = 2000;             // survival = reaching this many steps within the limits
  imbrt::Tick start_tick = 0xFFF00000u;  // wraps ~52 steps in: every episode crosses the wrap
};

struct EpisodeResult {
  int steps = 0;
  bool survived = false;
  double worst_theta = 0;  // max |theta| of the true state
  double worst_x = 0;
  std::int64_t faults_injected = 0;   // steps whose sample path carried a fault, + lost commands
  std::int64_t faults_detected = 0;   // of those, flagged by the runtime
  std::int64_t false_alarms = 0;      // clean steps the runtime flagged
  std::int64_t nonfinite_commands = 0;  // commands leaving the step non-finite: must stay 0
  imbrt::HealthRecord health{};
};

struct TracePoint {
  int step = 0;
  double x = 0, theta = 0;            // truth at the sample time
  float estimate_x = 0, estimate_theta = 0;
  std::uint32_t faults = 0;
  imbrt::Mode mode = imbrt::Mode::nominal;
  imbrt::Verdict verdict = imbrt::Verdict::missing;
  float command = 0;
};

// Independent, reproducible seeds for the injectors of one episode.
std::uint64_t derive_seed(std::uint64_t seed, std::uint64_t stream);

}  // namespace imb::fault

#include "targets/fault_host/episode_runner.hpp"
