// The control step with stand-in models: estimation while samples are
// missing, the strategies as configurations, the actuator never seeing NaN,
// acknowledgement handling, and the mode switches reaching the command.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "core/plants/cartpole/runtime.hpp"
#include "core/control/strategy.hpp"
#include "tests/core/control/stand_in_models.hpp"
#include "sim/cartpole.hpp"

namespace imbrt {
using namespace cartpole;  // the plant these tests run
namespace {

using test::EulerVe;
using test::LinearPolicy;
using Step = ControlStep<LinearPolicy, EulerVe, LinearPolicy>;

StateVector state_of(const imb::plant::CartPoleState& s) {
  return imbrt::cartpole::to_state(s);
}

// Plant and step in lockstep; `deliver(k)` decides whether step k's sample arrives.
struct Loop {
  explicit Loop(Strategy s, ControlConfig base = {}) : step(actor, ve, fallback, apply_strategy(base, s)) {
    plant.reset(imb::plant::CartPoleState{0.05, 0.0, 0.03, 0.0});
    step.reset(now);
  }
  LinearPolicy actor = LinearPolicy::lqr();
  LinearPolicy fallback = LinearPolicy::lqr();
  EulerVe ve;
  imb::plant::CartPole plant;
  Step step;
  Tick now = 0;
  std::uint32_t seq = 0;
  StepOutput last{};
  StateVector sampled_truth{};  // the plant's state when the last sample was taken

  template <class Deliver>
  bool run(int steps, Deliver deliver) {
    for (int k = 0; k < steps; ++k) {
      SensorSample s;
      s.value = state_of(plant.state());  // `deliver` may corrupt it
      sampled_truth = s.value;
      s.present = deliver(k, s);
      s.sequence = seq++;
      s.stamp = now;
      last = step.step(s, now);
      if (!std::isfinite(last.command)) return false;
      if (plant.step(last.command).terminated) return false;
      now += 20000;
    }
    return true;
  }
};

bool always(int, SensorSample&) { return true; }

TEST(ControlStep, NominalEpisodeBalances) {
  Loop loop(Strategy::ve_bridging);
  EXPECT_TRUE(loop.run(500, always));
  EXPECT_EQ(loop.last.mode, Mode::nominal);
  EXPECT_EQ(loop.step.health().verdicts[static_cast<int>(Verdict::good)], 500u);
}

TEST(ControlStep, MissingSamplesAreBridgedByThePrediction) {
  Loop loop(Strategy::ve_bridging);
  ASSERT_TRUE(loop.run(100, always));
  ASSERT_TRUE(loop.run(20, [](int, SensorSample&) { return false; }));
  EXPECT_EQ(loop.last.mode, Mode::bridging);
  // The stand-in VE is the plant's own dynamics: dead reckoning tracks the truth.
  for (int i = 0; i < kStateDim; ++i)
    EXPECT_NEAR(loop.last.estimate[i], loop.sampled_truth[i], 1e-3f) << i;
  ASSERT_TRUE(loop.run(10, always));
  EXPECT_EQ(loop.last.mode, Mode::nominal);
}

TEST(ControlStep, HoldLastKeepsTheLastGoodMeasurement) {
  Loop loop(Strategy::hold_last);
  ASSERT_TRUE(loop.run(50, always));
  const StateVector held = loop.last.estimate;
  loop.run(5, [](int, SensorSample&) { return false; });
  EXPECT_EQ(loop.last.estimate, held);
  EXPECT_EQ(loop.last.mode, Mode::nominal);  // no failsafe in this baseline
}

// A slew limit well below the command (the default, 2, allows a full swing
// in one period and would pass an instant jump): the command must walk to
// zero by max_delta per period, never overshooting, then stay there.
TEST(ControlStep, ZeroActionRampsToZeroWhileTheSampleIsMissing) {
  ControlConfig base;
  base.actuator.max_delta = 0.02f;
  Loop loop(Strategy::zero_action, base);
  ASSERT_TRUE(loop.run(6, always));
  const float start = loop.last.command;
  ASSERT_GE(std::abs(start), 4 * base.actuator.max_delta) << "the command must be large enough to show a ramp";
  const int expected_steps = static_cast<int>(std::ceil(std::abs(start) / base.actuator.max_delta - 1e-4f));
  float previous = start;
  int steps = 0;
  while (previous != 0.0f && steps < 100) {
    loop.run(1, [](int, SensorSample&) { return false; });
    ++steps;
    const float want = std::copysign(std::max(std::abs(previous) - base.actuator.max_delta, 0.0f), start);
    EXPECT_NEAR(loop.last.command, want, 1e-5f) << "step " << steps << " of the ramp";
    previous = loop.last.command;
  }
  EXPECT_EQ(steps, expected_steps);
  loop.run(3, [](int, SensorSample&) { return false; });
  EXPECT_EQ(loop.last.command, 0.0f);
}

// A run whose first samples are lost (a blackout from power-up) has no state
// to act on: an actor with a bias must not push the cart on the zero
// placeholder. Every strategy commands 0 until the first good sample, then
// acts on it.
TEST(ControlStep, NothingIsCommandedBeforeTheFirstGoodSample) {
  for (Strategy s : {Strategy::ve_bridging, Strategy::hold_last, Strategy::zero_action,
                     Strategy::no_detection}) {
    Loop loop(s);
    loop.actor.bias = 0.5f;
    loop.fallback.bias = 0.5f;
    for (int k = 0; k < 8; ++k) {
      ASSERT_TRUE(loop.run(1, [](int, SensorSample&) { return false; }));
      EXPECT_EQ(loop.last.command, 0.0f) << to_string(s) << ", step " << k;
    }
    ASSERT_TRUE(loop.run(1, always));
    EXPECT_NE(loop.last.command, 0.0f) << to_string(s);
  }
}

TEST(ControlStep, LongBlackoutHandsOverToTheFallback) {
  ControlConfig base;
  base.failsafe.bridge_horizon_ticks = 10 * 20000;
  Loop loop(Strategy::ve_bridging, base);
  ASSERT_TRUE(loop.run(50, always));
  loop.run(12, [](int, SensorSample&) { return false; });
  EXPECT_EQ(loop.last.mode, Mode::fallback);
  EXPECT_EQ(loop.step.health().fallback_activations, 1u);
}

// The same blackout at rest (the plant's rest box, Profile::kRestAbs): the
// last command is held, no fallback.
TEST(ControlStep, LongBlackoutAtRestHoldsTheLastCommand) {
  ControlConfig base;
  base.failsafe.bridge_horizon_ticks = 10 * 20000;
  base.failsafe.hold_at_rest = true;  // off by default (docs/failsafe.md)
  Loop loop(Strategy::ve_bridging, base);
  ASSERT_TRUE(loop.run(400, always));  // the LQR settles the pole
  const float last = loop.step.applied_action();
  ASSERT_LE(std::fabs(last), Profile::kRestCommandAbs);
  for (int i = 0; i < kStateDim; ++i)
    ASSERT_LE(std::fabs(loop.step.estimate()[i] - Profile::kEquilibrium[i]), Profile::kRestAbs[i]) << i;
  loop.run(12, [](int, SensorSample&) { return false; });
  EXPECT_EQ(loop.last.mode, Mode::bridging);
  EXPECT_EQ(loop.last.command, last);
  EXPECT_EQ(loop.step.health().fallback_activations, 0u);
  EXPECT_EQ(loop.step.health().holds, 1u);
  EXPECT_GE(loop.step.health().steps_holding, 11u);
}

TEST(ControlStep, NanSensorNeverProducesANanCommand) {
  for (Strategy s : {Strategy::ve_bridging, Strategy::hold_last, Strategy::zero_action,
                     Strategy::no_detection}) {
    Loop loop(s);
    ASSERT_TRUE(loop.run(50, always));
    const bool finite = loop.run(30, [](int k, SensorSample& smp) {
      smp.value.fill(k % 2 ? std::numeric_limits<float>::quiet_NaN()
                           : std::numeric_limits<float>::infinity());
      return true;
    });
    EXPECT_TRUE(finite || loop.plant.done()) << to_string(s);
    EXPECT_TRUE(std::isfinite(loop.last.command)) << to_string(s);
  }
}

TEST(ControlStep, NoDetectionCountsTheSanitisedCommands) {
  Loop loop(Strategy::no_detection);
  ASSERT_TRUE(loop.run(50, always));
  loop.run(3, [](int, SensorSample& smp) {
    smp.value.fill(std::numeric_limits<float>::quiet_NaN());
    return true;
  });
  EXPECT_GE(loop.step.health().commands_sanitised, 3u);
}

TEST(ControlStep, UnacknowledgedCommandIsNotWhatTheVePredictsWith) {
  Loop loop(Strategy::ve_bridging);
  ASSERT_TRUE(loop.run(20, always));
  const float before = loop.step.applied_action();
  SensorSample s;
  s.present = true;
  s.stamp = loop.now;
  s.value = state_of(loop.plant.state());
  loop.step.step(s, loop.now);
  loop.step.acknowledge(false);
  EXPECT_EQ(loop.step.applied_action(), before);
  EXPECT_EQ(loop.step.health().commands_unacknowledged, 1u);
}

TEST(ControlStep, SameInputsGiveBitIdenticalOutputs) {
  auto trace = [] {
    Loop loop(Strategy::ve_bridging);
    std::vector<float> out;
    loop.run(300, [&](int k, SensorSample&) {
      out.push_back(loop.last.command);
      return k % 7 != 3;
    });
    return out;
  };
  EXPECT_EQ(trace(), trace());
}


// A step used straight from its constructor, never reset: its run starts at
// the first step's tick, so a missing first sample means bridging, not a
// timer that has "run" since tick 0.
TEST(ControlStep, NeverResetStepIsReadyAtItsFirstTick) {
  LinearPolicy actor = LinearPolicy::lqr(), fallback = LinearPolicy::lqr();
  EulerVe ve;
  Step fresh(actor, ve, fallback, ControlConfig{});
  Step reset(actor, ve, fallback, ControlConfig{});
  const Tick start = 0x80000000u;  // far from tick 0 in either direction
  reset.reset(start);
  SensorSample missing;
  missing.present = false;
  SensorSample good;
  good.present = true;
  good.value = {0.01f, 0.0f, 0.02f, 0.0f};
  for (int k = 0; k < 60; ++k) {
    const Tick now = start + static_cast<Tick>(k) * 20000u;
    SensorSample s = k < 3 || k % 5 == 0 ? missing : good;
    s.sequence = static_cast<std::uint32_t>(k);
    s.stamp = now;
    const StepOutput a = fresh.step(s, now), b = reset.step(s, now);
    ASSERT_NE(a.mode, Mode::safe_stop) << "step " << k;
    ASSERT_EQ(a.mode, b.mode) << "step " << k;
    ASSERT_EQ(a.command, b.command) << "step " << k;
  }
}

}  // namespace
}  // namespace imbrt
