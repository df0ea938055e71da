#pragma once
// A fault scenario: which injectors run, with what parameters. Loaded from
// TOML files (docs/scenarios.md); every field defaults to "no fault".
// The episode length is not part of a scenario: it is the campaign's --steps.
#include <array>
#include <string>
#include <vector>

#include "targets/fault_host/fault_window.hpp"

namespace imb::fault {

using Vec4 = std::array<double, 4>;
using ChannelMask = std::array<bool, 4>;

struct SensorFaults {
  double dropout_probability = 0;  // independent per sample
  double burst_rate = 0;           // probability per step that a dropout burst starts
  int burst_length = 0;            // steps per random burst
  FaultWindow blackout;            // scheduled blackouts (no sample at all)
  FaultWindow stuck;               // the masked channels repeat their value from the window's start
  ChannelMask stuck_channels{true, true, true, true};
  FaultWindow bias;
  Vec4 bias_value{0, 0, 0, 0};
  FaultWindow drift;               // a bias growing by `drift_rate` per step since the window opened
  Vec4 drift_rate{0, 0, 0, 0};
  FaultWindow noise;
  Vec4 noise_sigma{0, 0, 0, 0};
  FaultWindow non_finite;          // masked channels become NaN (or +Inf)
  ChannelMask non_finite_channels{false, false, true, false};
  bool non_finite_inf = false;
  FaultWindow late;                // the delivered sample is `late_delay` steps old
  int late_delay = 0;
};

struct LinkFaults {
  double loss_probability = 0;     // Bernoulli frame loss
  bool gilbert_elliott = false;    // two-state burst loss
  double ge_p_good_to_bad = 0;
  double ge_p_bad_to_good = 1;
  double ge_loss_good = 0;
  double ge_loss_bad = 1;
  double bit_flip_probability = 0; // per frame: flip `bit_flips` random bits
  int bit_flips = 1;
  double duplicate_probability = 0;
  double reorder_probability = 0;  // the frame is held back and delivered after the next one
  int delay_periods = 0;           // constant latency: every frame arrives this many periods late (0: none)
};

struct ActuatorFaults {
  double loss_probability = 0;     // the command never reaches the actuator (no ack)
};

struct Scenario {
  std::string name;
  std::string description;
  std::string source;  // file it was loaded from
  SensorFaults sensor;
  LinkFaults link;
  ActuatorFaults actuator;
};

// Throws std::runtime_error naming the file and the offending key.
Scenario load_scenario(const std::string& path);
// A set file lists scenario files (relative to the set file): `scenarios = [ "a.toml", … ]`.
std::vector<std::string> load_scenario_set(const std::string& path);

}  // namespace imb::fault
