#pragma once
// One episode of the fault-injection host target: a simulated plant and the
// runtime in lockstep, with the scenario's injectors between them, for any
// plant (a profile and its simulation: targets/fault_host/lockstep.hpp).
// Same networks + config + scenario + seed ⇒ bit-identical result.
#include <cstdint>
#include <vector>

#include "core/base/tick.hpp"
#include "core/control/health.hpp"
#include "targets/fault_host/scenario.hpp"

namespace imb::fault {

struct EpisodeOptions {
  std::uint64_t seed = 1;
  int steps = 2000;             // survival = reaching this many steps without failing (the plant's monitor)
  imbrt::Tick start_tick = 0xFFF00000u;  // wraps ~52 steps in: every episode crosses the wrap
};

struct EpisodeResult {
  int steps = 0;
  bool survived = false;
  std::vector<double> worst;          // the plant's worst-case values (its monitor's kReported, in order)
  std::int64_t faults_injected = 0;   // steps whose sample path carried a fault, + lost commands
  std::int64_t faults_detected = 0;   // of those, flagged by the runtime
  std::int64_t false_alarms = 0;      // clean steps the runtime flagged
  std::int64_t nonfinite_commands = 0;  // commands leaving the step non-finite: must stay 0
  imbrt::HealthRecord health{};
};

// One step of a traced episode: the true state at the sample time (the
// plant's observation, the runtime's channels) and the runtime's estimate
// (NaN where it is not known: under HIL it stays on the device).
struct TracePoint {
  int step = 0;
  std::vector<double> truth;
  std::vector<float> estimate;
  std::uint32_t faults = 0;
  imbrt::Mode mode = imbrt::Mode::nominal;
  imbrt::Verdict verdict = imbrt::Verdict::missing;
  float command = 0;
};

// Independent, reproducible seeds for the injectors of one episode.
std::uint64_t derive_seed(std::uint64_t seed, std::uint64_t stream);

}  // namespace imb::fault

#include "targets/fault_host/episode_runner.hpp"
