// Latency compensation: a sample stamped whole periods ago is propagated to
// now through the VE with the actions applied since, validated as that
// propagated state, and the work per step stays the same whatever the lag.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <vector>

#include "core/control/strategy.hpp"
#include "core/plants/cartpole/runtime.hpp"
#include "sim/cartpole.hpp"
#include "tests/core/control/stand_in_models.hpp"

namespace imbrt {
namespace {

using test::EulerVe;
using test::LinearPolicy;

// The cart-pole with a longer staleness limit, so the history holds 3 periods.
struct LongLagProfile : cartpole::Profile {
  static constexpr std::uint32_t kMaxSampleAgeUs = 70000;
  static constexpr int kMaxLagPeriods = static_cast<int>(kMaxSampleAgeUs / kControlPeriodUs);
};
static_assert(LongLagProfile::kMaxLagPeriods == 3);

// The plant's own dynamics (a perfect VE), counting its evaluations.
struct CountingVe {
  static constexpr int kIn = 5;
  static constexpr int kOut = 4;
  EulerVe ve;
  mutable int evaluations = 0;
  void forward(const std::array<float, 5>& in, std::array<float, 4>& out) const {
    ++evaluations;
    ve.forward(in, out);
  }
};

// The LQR plus a ±0.5 dither that flips every call: consecutive applied
// actions differ by ~1, so replaying the history in the wrong order, or with
// the wrong action, shows.
struct DitheredPolicy {
  static constexpr int kIn = 4;
  static constexpr int kOut = 1;
  LinearPolicy lqr = LinearPolicy::lqr();
  mutable bool flip = false;
  void forward(const std::array<float, 4>& s, std::array<float, 1>& a) const {
    lqr.forward(s, a);
    flip = !flip;
    a[0] += flip ? 0.5f : -0.5f;
  }
};

LinearPolicy make_actor(const LinearPolicy*) { return LinearPolicy::lqr(); }
DitheredPolicy make_actor(const DitheredPolicy*) { return {}; }

// Plant and step in lockstep; every sample is `delay(k)` periods old (stamped
// when it was taken). Missing while `delay(k)` < 0.
template <class Plant, class Actor = LinearPolicy>
struct DelayedLoop {
  using Step = ControlStepT<Plant, Actor, CountingVe, LinearPolicy>;
  explicit DelayedLoop(Strategy s, ControlConfigT<Plant> base = {})
      : step(actor, ve, fallback, apply_strategy(base, s)) {
    plant.reset(imb::plant::CartPoleState{0.05, 0.0, 0.03, 0.0});
    step.reset(now);
  }
  Actor actor = make_actor(static_cast<const Actor*>(nullptr));
  LinearPolicy fallback = LinearPolicy::lqr();
  CountingVe ve;
  imb::plant::CartPole plant;
  Step step;
  Tick now = 0xFFFFF000u;  // wraps within the first step: ages are elapsed ticks
  std::uint32_t seq = 0;
  std::vector<cartpole::StateVector> truth;  // truth[k]: the plant at step k
  std::vector<int> evaluations_per_step;
  StepOutputT<Plant> last{};

  template <class Delay>
  bool run(int steps, Delay delay) {
    for (int k = 0; k < steps; ++k) {
      truth.push_back(cartpole::to_state(plant.state()));
      const int at = static_cast<int>(truth.size()) - 1;
      const int d = delay(at);
      SensorSampleT<Plant> s;
      s.present = d >= 0;  // until the plant has a past, the sample is fresh
      const int taken = s.present && d <= at ? at - d : at;
      s.value = truth[taken];
      s.stamp = now - static_cast<std::uint32_t>(at - taken) * 20000u;
      s.sequence = seq++;
      const int before = ve.evaluations;
      last = step.step(s, now);
      evaluations_per_step.push_back(ve.evaluations - before);
      if (!std::isfinite(last.command)) return false;
      if (plant.step(last.command).terminated) return false;
      now += 20000;
    }
    return true;
  }
  const cartpole::StateVector& current() const { return truth.back(); }
};

template <class Loop>
void expect_estimate_is_current(const Loop& loop, float tolerance) {
  for (int i = 0; i < cartpole::kStateDim; ++i)
    EXPECT_NEAR(loop.last.estimate[i], loop.current()[i], tolerance) << "component " << i;
}

TEST(Latency, OnePeriodOldSampleIsBroughtToNow) {
  DelayedLoop<cartpole::Profile> loop(Strategy::ve_bridging);
  ASSERT_TRUE(loop.run(30, [](int) { return 1; }));  // the pole is still moving
  // Not the sample itself: the plant has moved since it was taken.
  const auto& raw = loop.truth[loop.truth.size() - 2];
  float moved = 0;
  for (int i = 0; i < cartpole::kStateDim; ++i) moved = std::fmax(moved, std::fabs(raw[i] - loop.current()[i]));
  ASSERT_GT(moved, 1e-3f);
  expect_estimate_is_current(loop, 1e-4f);
}

TEST(Latency, SamplesUpToTheHistoryLengthAreBroughtToNow) {
  for (int lag = 0; lag <= LongLagProfile::kMaxLagPeriods; ++lag) {
    DelayedLoop<LongLagProfile, DitheredPolicy> loop(Strategy::ve_bridging);
    // A command that changes every step: the history must be replayed in order.
    ASSERT_TRUE(loop.run(200, [lag](int) { return lag; })) << lag;
    expect_estimate_is_current(loop, 1e-4f);
    EXPECT_EQ(loop.step.health().verdicts[static_cast<int>(Verdict::good)], 200u) << lag;
  }
}

TEST(Latency, ConstantLatencyDoesNotTripTheResidualOrTheFallback) {
  DelayedLoop<cartpole::Profile> loop(Strategy::ve_bridging);
  ASSERT_TRUE(loop.run(1000, [](int) { return 1; }));
  const HealthRecord& h = loop.step.health();
  EXPECT_EQ(h.verdicts[static_cast<int>(Verdict::good)], 1000u);
  EXPECT_EQ(h.verdicts[static_cast<int>(Verdict::residual)], 0u);
  EXPECT_EQ(h.fallback_activations, 0u);
  EXPECT_EQ(h.steps_in_mode[static_cast<int>(Mode::nominal)], 1000u);
  EXPECT_LT(h.last_residual, 0.1f);  // the propagated sample agrees with the prediction
}

TEST(Latency, OlderThanTheHistoryIsStaleWhateverMaxAgeSays) {
  ControlConfigT<cartpole::Profile> cfg;
  cfg.validator.max_age_ticks = 1'000'000;  // would let a 2-period-old sample through
  DelayedLoop<cartpole::Profile> loop(Strategy::ve_bridging, cfg);
  ASSERT_TRUE(loop.run(50, [](int) { return 0; }));
  ASSERT_TRUE(loop.run(1, [](int) { return 2; }));
  EXPECT_EQ(loop.last.verdict, Verdict::stale);
  ASSERT_TRUE(loop.run(1, [](int) { return 1; }));
  EXPECT_EQ(loop.last.verdict, Verdict::good);
}

TEST(Latency, BaselinesTakeTheSampleAsCurrent) {
  DelayedLoop<cartpole::Profile> loop(Strategy::hold_last);
  ASSERT_TRUE(loop.run(100, [](int) { return 1; }));
  const auto& raw = loop.truth[loop.truth.size() - 2];
  for (int i = 0; i < cartpole::kStateDim; ++i) EXPECT_EQ(loop.last.estimate[i], raw[i]) << i;
}

TEST(Latency, VeWorkPerStepIsTheSameWhateverTheLag) {
  DelayedLoop<LongLagProfile> loop(Strategy::ve_bridging);
  // Fresh, every lag in the history, missing, beyond the history (stale).
  ASSERT_TRUE(loop.run(60, [](int k) { return k % 10 == 9 ? -1 : k % 5; }));
  // Propagation through the older actions of the history, then one pass that
  // is both the prediction and the last propagation step.
  static_assert(DelayedLoop<LongLagProfile>::Step::kVeEvaluationsPerStep == LongLagProfile::kMaxLagPeriods);
  static_assert(DelayedLoop<cartpole::Profile>::Step::kVeEvaluationsPerStep == 1);
  for (std::size_t k = 0; k < loop.evaluations_per_step.size(); ++k)
    EXPECT_EQ(loop.evaluations_per_step[k], DelayedLoop<LongLagProfile>::Step::kVeEvaluationsPerStep) << k;
  EXPECT_GT(loop.step.health().verdicts[static_cast<int>(Verdict::stale)], 0u);
  EXPECT_GT(loop.step.health().verdicts[static_cast<int>(Verdict::missing)], 0u);
}

TEST(Latency, UnacknowledgedCommandIsNotWhatThePropagationReplays) {
  DelayedLoop<cartpole::Profile, DitheredPolicy> loop(Strategy::ve_bridging);
  ASSERT_TRUE(loop.run(100, [](int) { return 1; }));
  // The actuator kept the previous command: the plant moves with that one.
  const float held = loop.step.applied_action();
  loop.truth.push_back(cartpole::to_state(loop.plant.state()));
  SensorSampleT<cartpole::Profile> s;
  s.present = true;
  s.value = loop.truth.back();
  s.stamp = loop.now;
  loop.step.step(s, loop.now);
  loop.step.acknowledge(false);
  loop.plant.step(held);
  loop.now += 20000;
  ASSERT_TRUE(loop.run(1, [](int) { return 1; }));
  EXPECT_EQ(loop.last.verdict, Verdict::good);  // not replaced by the prediction
  expect_estimate_is_current(loop, 1e-4f);
}

}  // namespace
}  // namespace imbrt
