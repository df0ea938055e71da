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

// What the trainer and `imb eval` need of a plant beyond its dynamics: a
// "task" (one struct a plant, in sim/<plant>.hpp). Observations are the
// simulator's observe() vectors, in double; a VE predicts them, so every
// rule here is a function of observations.
//   Sim                               the SimulatedPlant
//   make_params(max_steps, friction)  the simulation for a run (kHasFriction:
//                                     whether the plant has a friction parameter)
//   score(p, s, a, s2, shaping)       the per-step score the trainer learns and
//                                     the gate compares (kShapes: whether shaping applies)
//   failed(p, s2)                     a predicted observation is terminal
//   failure_score(p, shaping)         the score of a non-finite prediction
//   episode_measure(steps, score)     what avg40, PT, the gate's arming compare
//   Survival                          the one definition of "the episode held"
//   lqr_step(p, x, a), kLqrDim        the dynamics in the LQR's coordinates
//                                     (deviation from the operating point)
//   fallback_weights(k)               a = -K x as weights on the observation
//   defaults (kDefaultObsScale, kDefaultDeltaScale, kDefaultLqrQ, kDefaultLqrR,
//   kDefaultArmScore, kDefaultPtThreshold): the trainer's per-plant defaults
//   action_scale(p)                   the actuator's physical units per unit action
//   angle(s), position(s), kHasPosition: what `imb eval` reports of control quality

// Optional reward shaping on top of a task's score (0 = off): penalties on the
// squared angle and position, each normalised by its limit.
struct RewardShaping {
  double theta_weight = 0;
  double x_weight = 0;
};

// How `imb report` presents a plant's runs: an optional `struct Report` in
// its task (tools/experiments/report_plant.hpp reads it; every member optional):
//   kName        display name, for titles
//   kMeasure     what avg40 averages: "steps" (episode length) or "return"
//   kLevels      std::array<int, N>: avg40 levels the reach tables track
//   kTestLevels  std::array<int, N>: levels of the checkpoint tests' mean return
//   kSurvived    the word for a test episode that survived ("balanced")
//   kReference   a sentence of reference results for report.md
//   kMarks       std::array<ReportMark, N>: reference points on the episode plot
//   kPlotMin, kPlotMax  the y range of the learning curves (else automatic)
struct ReportMark {
  double episode, level;
  const char* label;
  bool filled;  // filled point, label right of it; else open, label left
};

template <class T>
concept PlantTask = requires(const typename T::Sim::Params& p, const std::array<double, T::Sim::kObservationDim>& o,
                             const RewardShaping& w, typename T::Survival survival,
                             const typename T::Sim::State& state, const std::array<double, T::kLqrDim>& x) {
  requires SimulatedPlant<typename T::Sim>;
  { T::kHasFriction } -> std::convertible_to<bool>;
  { T::kShapes } -> std::convertible_to<bool>;
  { T::make_params(1, 0.0) } -> std::same_as<typename T::Sim::Params>;
  { T::score(p, o, 0.0, o, w) } -> std::same_as<double>;
  { T::failed(p, o) } -> std::same_as<bool>;
  { T::failure_score(p, w) } -> std::same_as<double>;
  { T::episode_measure(1, 0.0) } -> std::same_as<double>;
  survival.on_state(p, state);
  { survival.survived(p, 1) } -> std::same_as<bool>;
  { T::lqr_step(p, x, 0.0) } -> std::same_as<std::array<double, T::kLqrDim>>;
  { T::fallback_weights(x) } -> std::same_as<std::array<double, T::Sim::kObservationDim>>;
  { T::angle(state) } -> std::same_as<double>;
  { T::action_scale(p) } -> std::same_as<double>;
  { T::position(state) } -> std::same_as<double>;
  { T::kDefaultObsScale } -> std::convertible_to<std::array<float, T::Sim::kObservationDim>>;
  { T::kDefaultDeltaScale } -> std::convertible_to<std::array<float, T::Sim::kObservationDim>>;
  { T::kDefaultLqrQ } -> std::convertible_to<std::array<double, T::kLqrDim>>;
  { T::kDefaultLqrR } -> std::convertible_to<double>;
  { T::kDefaultArmScore } -> std::convertible_to<double>;
  { T::kDefaultPtThreshold } -> std::convertible_to<double>;
  { T::kHasPosition } -> std::convertible_to<bool>;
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
