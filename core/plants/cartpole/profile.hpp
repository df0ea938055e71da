#pragma once
// The cart-pole plant profile: every fact the generic control code
// (core/control/) and the host tools need about this plant, in one place.
// A second plant is a second folder next to this one with the same members.
#include <array>
#include <cstdint>

#include "core/nn/dense.hpp"
#include "core/nn/dense_view.hpp"
#include "core/nn/mlp.hpp"
#include "core/plants/plant_profile.hpp"

namespace imbrt {

// The compiled network shapes the cart-pole product ships
// (docs/architecture.md, "core/ contracts"). S is float or Fixed16; L is the
// layer kind: DenseT (weights copied into the model) or DenseViewT (weights
// read in place from the blob, core/nn/dense_view.hpp).

// 4 (x, x_dot, theta, theta_dot) -> 64 ReLU -> 64 ReLU -> 1 tanh: action in
// [-1, 1]; force = action_scale · action.
template <class S, template <class, int, int, Activation> class L = DenseT>
using CartpoleActor = MlpT<S, L<S, 4, 64, Activation::relu>, L<S, 64, 64, Activation::relu>,
                           L<S, 64, 1, Activation::tanh>>;

// 5 (x, x_dot, theta, theta_dot, a) -> 64 ReLU -> 64 ReLU -> 4 identity,
// residual: predicts s' = s + delta.
template <class S, template <class, int, int, Activation> class L = DenseT>
using CartpoleVe = ResidualMlpT<S, L<S, 5, 64, Activation::relu>, L<S, 64, 64, Activation::relu>,
                                L<S, 64, 4, Activation::identity>>;

// 4 -> 1 identity: linear state feedback (LQR gains), output in action units.
template <class S, template <class, int, int, Activation> class L = DenseT>
using CartpoleFallback = MlpT<S, L<S, 4, 1, Activation::identity>>;

namespace cartpole {

struct Profile {
  static constexpr int kStateDim = 4;
  using State = std::array<float, kStateDim>;
  // Named components of the state vector.
  static constexpr int kX = 0, kXDot = 1, kTheta = 2, kThetaDot = 3;
  static constexpr std::array<const char*, kStateDim> kStateNames{"x", "x_dot", "theta", "theta_dot"};
  // The actor's action in [-1, 1]; the cart is pushed with kActionScale · action.
  static constexpr const char* kActionName = "force";
  static constexpr const char* kActionUnit = "N";
  static constexpr float kActionScale = 10.0f;  // Gym's force_mag
  // Safe stop brakes on this component: command = −brake_gain · state[kBrakeIndex].
  static constexpr int kBrakeIndex = kXDot;
  static constexpr std::uint32_t kControlPeriodUs = 20000;  // 50 Hz, the plant's integration step
  static constexpr const char* kPlantId = "cartpole";
  // Staleness limit (default max_age): a sample older than this is late.
  static constexpr std::uint32_t kMaxSampleAgeUs = 30000;
  // Latency compensation: a sample up to this many whole periods old is
  // propagated to now through the VE (the applied-action history's length).
  static constexpr int kMaxLagPeriods = static_cast<int>(kMaxSampleAgeUs / kControlPeriodUs);

  // Boxes around the upright equilibrium (the origin), |component| ≤ bound.
  // Velocity bounds that should not trigger are simply large.
  static constexpr State kEquilibrium{0.0f, 0.0f, 0.0f, 0.0f};
  static constexpr State kGuardAbs{1.8f, 1e6f, 0.15f, 1e6f};     // leave it → fallback (performance guard)
  static constexpr State kRecoveryAbs{1.0f, 1.0f, 0.05f, 0.5f};  // back inside → the actor may resume
  static constexpr State kLimitAbs{2.4f, 1e6f, 0.2095f, 1e6f};   // the plant's own limits → safe stop
  // At rest (docs/failsafe.md, "Hold at rest"): the pole still and upright,
  // the cart slow (anywhere on the track), and |last command| ≤ 0.1. Data
  // lost then: the last command is held, which the measured sweep shows
  // survives longer than acting on the dead reckoning.
  static constexpr State kRestAbs{1e6f, 0.1f, 0.01f, 0.1f};
  static constexpr float kRestCommandAbs = 0.1f;
  // VE bridging isolates a faulty channel instead of refusing the sample:
  // a 3° θ bias for 5 s went from 0 to 100 % survival (docs/failsafe.md).
  static constexpr bool kIsolatesChannels = true;
  // Safe stop brakes the cart; the pole then falls: stopping is not safe,
  // only the least harm once the limits are reached or the data is gone.
  static constexpr bool kStoppingIsSafe = false;
  static constexpr const char* kSafeStop = "brake the cart (the pole falls)";
  // The fallback is the LQR of the upright linearisation (sim/lqr.hpp); it
  // is trusted anywhere inside the plant's limits.
  static constexpr bool kHasLinearFallback = true;
  static constexpr State kFallbackRegionAbs = kLimitAbs;

  // Sample validation defaults.
  static constexpr State kSensorRangeAbs{4.8f, 20.0f, 1.6f, 30.0f};      // sensor's physical measuring range
  static constexpr State kMaxStep{0.3f, 0.6f, 0.15f, 1.0f};              // plausible change per period
  static constexpr State kResidualAbs{0.02f, 0.08f, 0.02f, 0.08f};       // one-step VE residual bound
  // With a blob that carries the VE's calibrated one-step error bound (its
  // held-out 99.9th percentile), the residual bound is kVeBoundSafety × that,
  // at least kResidualFloorAbs (configure_from_blob, docs/runtime.md): the
  // calibration saw noise-free simulated steps, not sensor noise. The floor is
  // the default itself: with channel isolation a tighter bound isolates
  // channels for ordinary sensor noise (bench/results/ve-fit, "The floor").
  static constexpr float kVeBoundSafety = 4.0f;
  static constexpr State kResidualFloorAbs = kResidualAbs;
  static constexpr State kDriftAbs{0.06f, 0.25f, 0.03f, 0.25f};          // bound on the leaky residual sum

  template <class S, template <class, int, int, Activation> class L = DenseT>
  using Actor = CartpoleActor<S, L>;
  template <class S, template <class, int, int, Activation> class L = DenseT>
  using Ve = CartpoleVe<S, L>;
  template <class S, template <class, int, int, Activation> class L = DenseT>
  using Fallback = CartpoleFallback<S, L>;
};
static_assert(PlantProfile<Profile>);

// The plant's state as the runtime's float vector, from any struct with the
// four named members (the simulator's CartPoleState, a trace row): the one
// conversion.
template <class PlantState>
constexpr Profile::State to_state(const PlantState& s) {
  return {static_cast<float>(s.x), static_cast<float>(s.x_dot), static_cast<float>(s.theta),
          static_cast<float>(s.theta_dot)};
}

}  // namespace cartpole
}  // namespace imbrt
