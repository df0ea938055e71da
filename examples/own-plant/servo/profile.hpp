#pragma once
// The runtime half of the example's own plant, a mass–spring–damper position
// servo (sim.hpp has its dynamics): a profile satisfying imbrt::PlantProfile
// (core/plants/plant_profile.hpp of the installed package). Firmware-safe:
// no heap, no exceptions; the firmware (firmware/fw_servo.cpp) and the host
// program compile the same networks from it.
//
// State (what the sensor reports): the carriage's position error x [m]
// from the set point and its velocity v [m/s]. Action: the motor force,
// 5 N · a. The operating point is x = v = 0.
#include <array>
#include <cstdint>

#include "core/nn/dense.hpp"
#include "core/nn/dense_view.hpp"
#include "core/nn/mlp.hpp"
#include "core/plants/plant_profile.hpp"

namespace servo {

using imbrt::Activation;

struct Profile {
  static constexpr int kStateDim = 2;
  using State = std::array<float, kStateDim>;
  static constexpr int kPosition = 0, kVelocity = 1;
  static constexpr std::array<const char*, kStateDim> kStateNames{"position", "velocity"};
  static constexpr const char* kActionName = "force";
  static constexpr const char* kActionUnit = "N";
  static constexpr float kActionScale = 5.0f;               // the motor's peak force
  static constexpr std::uint32_t kControlPeriodUs = 20000;  // 50 Hz
  static constexpr const char* kPlantId = "msd-servo";
  static constexpr std::uint32_t kMaxSampleAgeUs = 30000;  // 1.5 periods
  static constexpr int kMaxLagPeriods = static_cast<int>(kMaxSampleAgeUs / kControlPeriodUs);

  static constexpr State kEquilibrium{0.0f, 0.0f};
  // Resets lie within 0.5 m and 0.5 m/s; beyond 0.8 m the actor is off its
  // training distribution: the LQR takes over until it is back within 0.3 m.
  static constexpr State kGuardAbs{0.8f, 3.0f};
  static constexpr State kRecoveryAbs{0.3f, 1.0f};
  static constexpr State kLimitAbs{1.0f, 5.0f};  // the end stops at ±1 m: safe stop

  static constexpr State kSensorRangeAbs{1.5f, 8.0f};
  // Per 20 ms: |Δx| ≤ 5 m/s · 0.02 s; |Δv| ≤ (5 + 4 · 1 + 0.4 · 5 + 1.5) N / 1 kg · 0.02 s.
  static constexpr State kMaxStep{0.15f, 0.3f};
  static constexpr State kResidualAbs{0.01f, 0.05f};
  static constexpr float kVeBoundSafety = 4.0f;
  static constexpr State kResidualFloorAbs{0.002f, 0.01f};
  static constexpr State kDriftAbs{0.05f, 0.25f};

  // Stopping is safe: the spring and damper bring the carriage to rest
  // (off the set point by the load's deflection, but inside the end stops).
  static constexpr int kBrakeIndex = kVelocity;
  static constexpr bool kStoppingIsSafe = true;
  static constexpr const char* kSafeStop = "brake the carriage (the spring holds it inside the end stops)";
  // The LQR of the linearised servo holds anywhere inside the end stops.
  static constexpr bool kHasLinearFallback = true;
  static constexpr State kFallbackRegionAbs{1.0f, 5.0f};

  // 2 -> 32 ReLU -> 32 ReLU -> 1 tanh (force = 5 N · action).
  template <class S, template <class, int, int, Activation> class L = imbrt::DenseT>
  using Actor = imbrt::MlpT<S, L<S, 2, 32, Activation::relu>, L<S, 32, 32, Activation::relu>,
                            L<S, 32, 1, Activation::tanh>>;
  // 3 (state, action) -> 32 ReLU -> 32 ReLU -> 2, residual: s' = s + delta.
  template <class S, template <class, int, int, Activation> class L = imbrt::DenseT>
  using Ve = imbrt::ResidualMlpT<S, L<S, 3, 32, Activation::relu>, L<S, 32, 32, Activation::relu>,
                                 L<S, 32, 2, Activation::identity>>;
  // 2 -> 1 identity: the LQR's state feedback.
  template <class S, template <class, int, int, Activation> class L = imbrt::DenseT>
  using Fallback = imbrt::MlpT<S, L<S, 2, 1, Activation::identity>>;
};
static_assert(imbrt::PlantProfile<Profile>);

}  // namespace servo
