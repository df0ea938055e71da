#pragma once
// A fault scenario: which injectors run, with what parameters. Loaded from
// TOML files (docs/scenarios.md) for one plant: its per-channel vectors are
// sized and named by the plant's channels (the profile's kStateNames); every
// field defaults to "no fault". The keys, their parsers, their docs and
// their fault bits are one table (scenario_keys.hpp).
// The episode length is not part of a scenario: it is the campaign's --steps.
#include <array>
#include <cstddef>
#include <string>
#include <vector>

#include "core/plants/plant_profile.hpp"
#include "targets/fault_host/fault_window.hpp"

namespace imb::fault {

// The plant's channel names, in the state vector's order.
using ChannelNames = std::vector<std::string>;

template <imbrt::PlantProfile P>
[[gnu::noinline]] ChannelNames channel_names_of() {
  return ChannelNames(P::kStateNames.begin(), P::kStateNames.end());
}

// One number per channel; empty: zero on every channel.
using ChannelValues = std::vector<double>;
// Which channels a fault touches; empty: every channel.
using ChannelMask = std::vector<bool>;

inline bool touches(const ChannelMask& m, std::size_t channel) { return m.empty() || m[channel]; }
inline double value_at(const ChannelValues& v, std::size_t channel) { return v.empty() ? 0.0 : v[channel]; }

struct SensorFaults {
  double dropout_probability = 0;  // independent per sample
  double burst_rate = 0;           // probability per step that a dropout burst starts
  int burst_length = 0;            // steps per random burst
  FaultWindow blackout;            // scheduled blackouts (no sample at all)
  FaultWindow stuck;               // the masked channels repeat their value from the window's start
  ChannelMask stuck_channels;
  FaultWindow bias;
  ChannelValues bias_value;
  FaultWindow drift;               // a bias growing by `drift_rate` per step since the window opened
  ChannelValues drift_rate;
  FaultWindow noise;
  ChannelValues noise_sigma;
  FaultWindow non_finite;          // masked channels become NaN (or +Inf)
  ChannelMask non_finite_channels;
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

// Throws std::runtime_error naming the file and the offending key (a vector
// of the wrong length: the file, the key and the plant's channel names).
Scenario load_scenario(const std::string& path, const ChannelNames& channels);
// A set file lists scenario files (relative to the set file): `scenarios = [ "a.toml", … ]`.
std::vector<std::string> load_scenario_set(const std::string& path);

// Throws std::runtime_error naming the scenario's file and key when one of
// its per-channel vectors is not sized for `channels` (a scenario built in
// code, or loaded for another plant).
void require_sized_for(const Scenario& s, const ChannelNames& channels);
// The same for sensor faults alone, by the number of channels.
void require_sized_for(const SensorFaults& f, std::size_t channels);

}  // namespace imb::fault
