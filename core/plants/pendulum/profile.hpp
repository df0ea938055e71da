#pragma once
// Gymnasium's Pendulum-v1 (sim/pendulum.hpp) as a runtime plant profile
// (the contract: core/plants/plant_profile.hpp).
//
// The state vector is Gymnasium's observation (cos θ, sin θ, θ̇), θ = 0
// upright — what a resolver or an encoder front end reports — not the angle:
// an angle wraps at ±π, right where every swing-up passes, and a jump of 2π
// there would break what the runtime assumes of a channel: the validator's
// rate check (|Δ| per period), the VE's residual prediction s' = s + δ and
// its drift sum, and the actor's continuity. (cos θ, sin θ) never jump:
// |Δ| ≤ |Δθ| ≤ 8 rad/s · 0.05 s. The networks take this vector as it is,
// as Gymnasium's agents do. The operating point is upright: (1, 0, 0).
//
// What differs from the cart-pole, for the runtime:
//   - the actor swings up from anywhere, so there is no performance guard
//     box (an upright box would hand every swing-up to the fallback);
//   - the linear fallback (LQR of the upright linearisation) holds the
//     pendulum only near upright (kFallbackRegionAbs): with |u| ≤ 2 N·m it
//     cannot hold beyond sin θ = 0.4 (3u ≥ 15 sin θ), let alone swing up;
//   - stopping is safe: zero torque (or damping) lets it hang down;
//   - no hard limits (θ̇ is bounded by the plant itself): no limit box.
// The thresholds are first estimates from the dynamics, but for the residual
// bound (measured, below); a trained VE's calibrated bound can only widen it
// (configure_from_blob).
#include <array>
#include <cstdint>

#include "core/nn/dense.hpp"
#include "core/nn/dense_view.hpp"
#include "core/nn/mlp.hpp"
#include "core/plants/plant_profile.hpp"

namespace imbrt::pendulum {

struct Profile {
  static constexpr int kStateDim = 3;
  using State = std::array<float, kStateDim>;
  static constexpr int kCosTheta = 0, kSinTheta = 1, kThetaDot = 2;
  static constexpr std::array<const char*, kStateDim> kStateNames{"cos_theta", "sin_theta", "theta_dot"};
  static constexpr const char* kActionName = "torque";
  static constexpr const char* kActionUnit = "N*m";
  static constexpr float kActionScale = 2.0f;  // Gymnasium's max_torque
  static constexpr std::uint32_t kControlPeriodUs = 50000;  // dt = 0.05 s
  static constexpr const char* kPlantId = "pendulum";
  static constexpr std::uint32_t kMaxSampleAgeUs = 75000;  // 1.5 periods, as the cart-pole's
  static constexpr int kMaxLagPeriods = static_cast<int>(kMaxSampleAgeUs / kControlPeriodUs);

  static constexpr State kEquilibrium{1.0f, 0.0f, 0.0f};  // upright, at rest
  static constexpr State kGuardAbs{1e6f, 1e6f, 1e6f};     // none: the swing-up leaves any upright box
  // Within about 0.2 rad of upright, slower than 1 rad/s (1 − cos 0.2 = 0.0199).
  static constexpr State kRecoveryAbs{0.02f, 0.2f, 1.0f};
  static constexpr State kLimitAbs{1e6f, 1e6f, 1e6f};  // none

  // The sensor reports |cos|, |sin| ≤ 1 and the plant clips |θ̇| to 8 rad/s.
  static constexpr State kSensorRangeAbs{1.05f, 1.05f, 10.0f};
  // Per 0.05 s: |Δcos|, |Δsin| ≤ 8 · 0.05 = 0.4; |Δθ̇| ≤ (15 + 3 · 2) · 0.05 = 1.05.
  static constexpr State kMaxStep{0.45f, 0.45f, 1.2f};
  // One-step VE residual bound: above the sensor noise a deployment sees (the
  // noise scenario's sigma 0.005 on cos/sin, 0.05 rad/s on θ̇: 8 and 6 sigma).
  // Without isolation a refused sample means dead reckoning, which this plant's
  // VE holds for under 2 s (bench/results/campaign-pendulum: the measured
  // reason, 0.02/0.08 and 0.03/0.25 against this bound).
  static constexpr State kResidualAbs{0.04f, 0.04f, 0.3f};
  static constexpr float kVeBoundSafety = 4.0f;
  // A calibrated bound may widen the check, never tighten it below the noise
  // (the cart-pole's rule, docs/runtime.md).
  static constexpr State kResidualFloorAbs = kResidualAbs;
  static constexpr State kDriftAbs{0.06f, 0.06f, 0.25f};

  // Safe stop damps the swing (command = −brake_gain · θ̇); zero torque
  // would do too: the pendulum comes to rest hanging down.
  static constexpr int kBrakeIndex = kThetaDot;
  static constexpr bool kStoppingIsSafe = true;
  static constexpr const char* kSafeStop = "damp the swing (the pendulum comes to rest hanging down)";
  // LQR near upright only: within about 0.3 rad (1 − cos 0.3 = 0.0447), slower than 1.5 rad/s.
  static constexpr bool kHasLinearFallback = true;
  static constexpr State kFallbackRegionAbs{0.045f, 0.3f, 1.5f};

  // 3 (cos θ, sin θ, θ̇) -> 64 ReLU -> 64 ReLU -> 1 tanh; torque = 2 N·m · action.
  template <class S, template <class, int, int, Activation> class L = DenseT>
  using Actor = MlpT<S, L<S, 3, 64, Activation::relu>, L<S, 64, 64, Activation::relu>, L<S, 64, 1, Activation::tanh>>;
  // 4 (state, action) -> 64 ReLU -> 64 ReLU -> 3 identity, residual: s' = s + delta.
  template <class S, template <class, int, int, Activation> class L = DenseT>
  using Ve = ResidualMlpT<S, L<S, 4, 64, Activation::relu>, L<S, 64, 64, Activation::relu>,
                          L<S, 64, 3, Activation::identity>>;
  // 3 -> 1 identity: the LQR's linear state feedback (the bias absorbs cos θ's offset).
  template <class S, template <class, int, int, Activation> class L = DenseT>
  using Fallback = MlpT<S, L<S, 3, 1, Activation::identity>>;
};
static_assert(PlantProfile<Profile>);

}  // namespace imbrt::pendulum
