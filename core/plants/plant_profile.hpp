#pragma once
// What a plant profile provides: the one contract between a plant folder
// (core/plants/<plant>/profile.hpp) and everything generic — the control step
// (core/control/), the blob loader (core/plants/plant_runtime.hpp) and the
// host tools. docs/architecture.md, "Adding a plant", lists the files a plant
// touches. The host simulator's contract is sim/plant_sim.hpp.
//
// Conventions every profile follows:
//   - The state vector is what the sensor reports, in physical units, one
//     float per channel; the networks take it as it is (no normalisation
//     layer: a profile that wants one picks channels that are already
//     well scaled, e.g. cos θ and sin θ rather than a wrapping angle).
//   - The action is one channel normalised to [−1, 1]; the actuator applies
//     kActionScale · action in kActionUnit.
//   - The guard, recovery, limit and fallback-region boxes are
//     |state[i] − kEquilibrium[i]| ≤ box[i]; a bound that should never
//     trigger is simply large (1e6).
#include <array>
#include <concepts>
#include <cstddef>
#include <cstdint>
#include <type_traits>

#include "core/blob/format.hpp"

namespace imbrt {

namespace plant_profile_detail {
constexpr std::size_t length(const char* s) {
  std::size_t n = 0;
  while (s[n] != '\0') ++n;
  return n;
}
template <class State>
constexpr bool all_positive(const State& v) {
  for (float c : v)
    if (!(c > 0.0f)) return false;
  return true;
}
template <class Net, int In, int Out>
concept NetworkShape = Net::kIn == In && Net::kOut == Out;
}  // namespace plant_profile_detail

template <class P>
concept PlantProfile = requires {
  // Identity: the blob's plant_id and control period must match these.
  { P::kPlantId } -> std::convertible_to<const char*>;
  { P::kControlPeriodUs } -> std::convertible_to<std::uint32_t>;
  // Dimensions and channel names (scenario files, traces and plots name
  // channels by these).
  { P::kStateDim } -> std::convertible_to<int>;
  typename P::State;
  { P::kStateNames } -> std::convertible_to<std::array<const char*, static_cast<std::size_t>(P::kStateDim)>>;
  { P::kActionName } -> std::convertible_to<const char*>;
  { P::kActionUnit } -> std::convertible_to<const char*>;
  { P::kActionScale } -> std::convertible_to<float>;
  // Timing of samples.
  { P::kMaxSampleAgeUs } -> std::convertible_to<std::uint32_t>;
  { P::kMaxLagPeriods } -> std::convertible_to<int>;
  // Boxes around the operating point (see the conventions above).
  { P::kEquilibrium } -> std::convertible_to<typename P::State>;
  { P::kGuardAbs } -> std::convertible_to<typename P::State>;     // leave it → fallback
  { P::kRecoveryAbs } -> std::convertible_to<typename P::State>;  // back inside → the actor may resume
  { P::kLimitAbs } -> std::convertible_to<typename P::State>;     // the plant's own limits → safe stop
  // Validator thresholds (core/control/validator.hpp).
  { P::kSensorRangeAbs } -> std::convertible_to<typename P::State>;
  { P::kMaxStep } -> std::convertible_to<typename P::State>;
  { P::kResidualAbs } -> std::convertible_to<typename P::State>;
  { P::kVeBoundSafety } -> std::convertible_to<float>;
  { P::kResidualFloorAbs } -> std::convertible_to<typename P::State>;
  { P::kDriftAbs } -> std::convertible_to<typename P::State>;
  // Safe stop: command = −brake_gain · state[kBrakeIndex]; whether the
  // plant is safe once stopped (an open-loop unstable plant is not), in
  // words for reports.
  { P::kBrakeIndex } -> std::convertible_to<int>;
  { P::kStoppingIsSafe } -> std::convertible_to<bool>;
  { P::kSafeStop } -> std::convertible_to<const char*>;
  // The fallback: a linear state feedback (from the linearisation at the
  // equilibrium) valid inside kFallbackRegionAbs, or none.
  { P::kHasLinearFallback } -> std::convertible_to<bool>;
  { P::kFallbackRegionAbs } -> std::convertible_to<typename P::State>;
  // Network shapes, for float and Fixed16 (S) and both layer kinds.
  typename P::template Actor<float>;
  typename P::template Ve<float>;
  typename P::template Fallback<float>;
} && std::same_as<typename P::State, std::array<float, static_cast<std::size_t>(P::kStateDim)>> &&
    (P::kStateDim > 0) && (P::kControlPeriodUs > 0) && (P::kMaxLagPeriods >= 0) &&
    (P::kBrakeIndex >= 0) && (P::kBrakeIndex < P::kStateDim) && (P::kActionScale > 0.0f) &&
    (plant_profile_detail::length(P::kPlantId) >= 1) &&
    (plant_profile_detail::length(P::kPlantId) <= blob::metadata::kPlantIdSize) &&
    plant_profile_detail::all_positive(P::kGuardAbs) && plant_profile_detail::all_positive(P::kRecoveryAbs) &&
    plant_profile_detail::all_positive(P::kLimitAbs) && plant_profile_detail::all_positive(P::kSensorRangeAbs) &&
    plant_profile_detail::all_positive(P::kResidualAbs) && plant_profile_detail::all_positive(P::kDriftAbs) &&
    plant_profile_detail::NetworkShape<typename P::template Actor<float>, P::kStateDim, 1> &&
    plant_profile_detail::NetworkShape<typename P::template Ve<float>, P::kStateDim + 1, P::kStateDim> &&
    plant_profile_detail::NetworkShape<typename P::template Fallback<float>, P::kStateDim, 1>;

}  // namespace imbrt
