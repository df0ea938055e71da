#pragma once
// What a host simulation of a plant provides (the trainer, `imb eval`, the
// fault-injection host and the HIL runner drive a plant through this): the
// sim-side half of a plant folder; the runtime half is the profile
// (core/plants/plant_profile.hpp).
//
//   reset(rng)      a draw from the plant's reset distribution (fixed draw order)
//   reset(state)    a given initial state
//   step(action)    one control period with the runtime's action in [−1, 1]
//                   (scaled to the plant's actuator, clipped, a non-finite
//                   action as zero): reward, termination, truncation
//   observe(state)  the runtime's state vector (the profile's channels), in double
#include <algorithm>
#include <array>
#include <cmath>
#include <concepts>
#include <cstddef>
#include <random>

namespace imb::plant {

struct StepResult {
  double reward;    // the plant's reward for this step (Gym's reward of the environment)
  bool terminated;  // a true terminal state (e.g. the plant left its limits)
  bool truncated;   // the time limit (max_steps) reached without termination: NOT terminal
};

// Maps an actor output to the admissible range [−1, 1]; a non-finite action
// (a faulty controller) is treated as zero so the plant stays well defined.
inline double clamp_action(double action) {
  if (!std::isfinite(action)) return 0.0;
  return std::clamp(action, -1.0, 1.0);
}

template <class T>
concept SimulatedPlant = requires(T plant, const T& c, std::mt19937_64& rng, const typename T::State& s,
                                  double action) {
  typename T::Params;
  typename T::State;
  { T::kObservationDim } -> std::convertible_to<int>;
  { plant.reset(rng) } -> std::same_as<const typename T::State&>;
  { plant.reset(s) } -> std::same_as<const typename T::State&>;
  { plant.step(action) } -> std::same_as<StepResult>;
  { c.state() } -> std::same_as<const typename T::State&>;
  { c.params() } -> std::same_as<const typename T::Params&>;
  { c.params().max_steps } -> std::convertible_to<int>;
  { c.steps() } -> std::same_as<int>;
  { c.done() } -> std::same_as<bool>;
  { T::observe(s) } -> std::same_as<std::array<double, static_cast<std::size_t>(T::kObservationDim)>>;
};

// A simulation fits a runtime profile when it observes the profile's channels.
template <class Sim, class Profile>
concept SimulationOf = SimulatedPlant<Sim> && Sim::kObservationDim == Profile::kStateDim;

// The runtime's float state vector from the simulator's state: the one
// conversion for any plant.
template <class Profile, class Sim>
  requires SimulationOf<Sim, Profile>
typename Profile::State runtime_state(const typename Sim::State& s) {
  const auto o = Sim::observe(s);
  typename Profile::State out{};
  for (std::size_t i = 0; i < out.size(); ++i) out[i] = static_cast<float>(o[i]);
  return out;
}

}  // namespace imb::plant
