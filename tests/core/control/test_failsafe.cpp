// Scenario tests of the failsafe state machine on simulated time: every
// transition, each debounce, recovery, and timing across the tick wrap.
#include <gtest/gtest.h>

#include "core/control/failsafe.hpp"

namespace imbrt {
namespace {

constexpr std::uint32_t kPeriod = 20000;

constexpr FailsafeConfig small_config() {
  FailsafeConfig c;
  c.bridge_horizon_ticks = 10 * kPeriod;
  c.stop_horizon_ticks = 30 * kPeriod;
  c.bridge_debounce = 2;
  c.envelope_debounce = 3;
  c.limit_debounce = 2;
  c.trust_samples = 5;
  c.settle_steps = 4;
  return c;
}

// Steps simulated time one period per call.
struct Sim {
  explicit Sim(Tick start = 1000) : now(start), state(failsafe_initial(start)) {}
  FailsafeConfig cfg = small_config();
  Tick now;
  FailsafeState state;
  Mode step(bool good, bool outside = false, bool inside = true, bool beyond = false) {
    now += kPeriod;
    FailsafeInputs in;
    in.sample_good = good;
    in.outside_envelope = outside;
    in.inside_recovery = inside;
    in.beyond_limits = beyond;
    state = failsafe_update(cfg, state, in, now);
    return state.mode;
  }
  Mode steps(int n, bool good) {
    for (int i = 0; i < n; ++i) step(good);
    return state.mode;
  }
};

TEST(Failsafe, GoodSamplesStayNominal) {
  Sim sim;
  EXPECT_EQ(sim.steps(100, true), Mode::nominal);
}

TEST(Failsafe, BadSamplesEnterBridgingAfterTheDebounce) {
  Sim sim;
  sim.steps(3, true);
  EXPECT_EQ(sim.step(false), Mode::nominal);  // debounce 2: one bad sample is tolerated
  EXPECT_EQ(sim.step(false), Mode::bridging);
}

TEST(Failsafe, AnIsolatedBadSampleDoesNotLeaveNominal) {
  Sim sim;
  for (int i = 0; i < 20; ++i) {
    EXPECT_EQ(sim.step(false), Mode::nominal);
    EXPECT_EQ(sim.step(true), Mode::nominal);
  }
}

TEST(Failsafe, TrustIsRestoredOnlyAfterConsecutiveGoodSamples) {
  Sim sim;
  sim.steps(2, false);
  ASSERT_EQ(sim.state.mode, Mode::bridging);
  EXPECT_EQ(sim.steps(4, true), Mode::bridging);
  EXPECT_EQ(sim.step(true), Mode::nominal);  // the 5th
}

TEST(Failsafe, ABadSampleDuringRecoveryRestartsTheCount) {
  Sim sim;
  sim.steps(2, false);
  sim.steps(4, true);
  sim.step(false);
  EXPECT_EQ(sim.steps(4, true), Mode::bridging);
  EXPECT_EQ(sim.step(true), Mode::nominal);
}

TEST(Failsafe, BridgingBeyondTheHorizonFallsBack) {
  Sim sim;
  sim.step(true);
  // 10 periods without a good sample are within the horizon, the 11th is not.
  EXPECT_EQ(sim.steps(10, false), Mode::bridging);
  EXPECT_EQ(sim.step(false), Mode::fallback);
}

// Escalate only when it helps: an outage that begins at rest holds the last
// command; neither the bridging horizon nor the (dead-reckoned) envelope
// escalates it, the stop horizon still does.
Mode step_at_rest(Sim& s, bool good, bool outside = false) {
  s.now += kPeriod;
  FailsafeInputs in;
  in.sample_good = good;
  in.outside_envelope = outside;
  in.inside_recovery = true;
  in.at_rest = true;
  s.state = failsafe_update(s.cfg, s.state, in, s.now);
  return s.state.mode;
}

TEST(Failsafe, AnOutageAtRestHoldsPastTheBridgingHorizonUntilTheStopHorizon) {
  Sim s;
  s.cfg.hold_at_rest = true;
  s.steps(10, true);
  for (int k = 0; k < 25; ++k) {
    EXPECT_EQ(step_at_rest(s, false, /*outside=*/k > 5), k < 1 ? Mode::nominal : Mode::bridging) << k;
    EXPECT_EQ(s.state.holding, k >= 1) << k;
  }
  for (int k = 0; k < 10 && s.state.mode != Mode::safe_stop; ++k) step_at_rest(s, false);
  EXPECT_EQ(s.state.mode, Mode::safe_stop) << "the stop horizon still applies";
  EXPECT_FALSE(s.state.stop_latched) << "the limits are not judged on a hold's dead reckoning";
  EXPECT_FALSE(s.state.holding);
}

TEST(Failsafe, AHoldEndsWithTheOutageAndNeedsRestToBegin) {
  Sim s;
  s.cfg.hold_at_rest = true;
  s.steps(10, true);
  step_at_rest(s, false);
  step_at_rest(s, false);
  ASSERT_TRUE(s.state.holding);
  s.step(true);
  EXPECT_FALSE(s.state.holding) << "the first good sample ends the hold";
  s.steps(4, true);
  EXPECT_EQ(s.state.mode, Mode::nominal);
  // Not at rest: the same outage bridges and falls back on the horizon.
  EXPECT_EQ(s.steps(12, false), Mode::fallback);
  EXPECT_FALSE(s.state.holding);
  // Switched off: never a hold.
  Sim off;
  off.steps(10, true);
  step_at_rest(off, false);
  step_at_rest(off, false);
  EXPECT_FALSE(off.state.holding);
}

TEST(Failsafe, LeavingTheEnvelopeFallsBackAfterTheDebounce) {
  Sim sim;
  sim.steps(5, true);
  EXPECT_EQ(sim.step(true, /*outside=*/true, false), Mode::nominal);
  EXPECT_EQ(sim.step(true, true, false), Mode::nominal);
  EXPECT_EQ(sim.step(true, true, false), Mode::fallback);
}

TEST(Failsafe, ABriefEnvelopeExcursionIsDebounced) {
  Sim sim;
  for (int i = 0; i < 10; ++i) {
    sim.step(true, true, false);
    sim.step(true, true, false);
    EXPECT_EQ(sim.step(true, false, false), Mode::nominal);
  }
}

TEST(Failsafe, FallbackReturnsToNominalOnlyWhenTrustedAndSettled) {
  Sim sim;
  sim.step(true);
  sim.steps(11, false);
  ASSERT_EQ(sim.state.mode, Mode::fallback);
  // Good data but outside the recovery envelope: stays in fallback.
  for (int i = 0; i < 10; ++i) EXPECT_EQ(sim.step(true, false, /*inside=*/false), Mode::fallback);
  // Inside: needs both 5 good samples (already) and 4 settled steps.
  EXPECT_EQ(sim.step(true), Mode::fallback);
  EXPECT_EQ(sim.step(true), Mode::fallback);
  EXPECT_EQ(sim.step(true), Mode::fallback);
  EXPECT_EQ(sim.step(true), Mode::nominal);
}

TEST(Failsafe, FallbackDoesNotDropToBridgingOnABadSample) {
  Sim sim;
  sim.step(true);
  sim.steps(11, false);
  ASSERT_EQ(sim.state.mode, Mode::fallback);
  sim.steps(3, true);
  EXPECT_EQ(sim.step(false), Mode::fallback);
}

TEST(Failsafe, NoGoodDataBeyondTheStopHorizonStops) {
  Sim sim;
  sim.step(true);
  EXPECT_EQ(sim.steps(30, false), Mode::fallback);
  EXPECT_EQ(sim.step(false), Mode::safe_stop);
}

TEST(Failsafe, NeverAGoodSampleStillEscalatesOnTime) {
  Sim sim;
  EXPECT_EQ(sim.steps(11, false), Mode::fallback);
  EXPECT_EQ(sim.steps(20, false), Mode::safe_stop);
}

TEST(Failsafe, SafeStopFromLostDataHandsBackToFallbackOnceTrusted) {
  Sim sim;
  sim.steps(31, false);
  ASSERT_EQ(sim.state.mode, Mode::safe_stop);
  EXPECT_EQ(sim.steps(4, true), Mode::safe_stop);
  EXPECT_EQ(sim.step(true), Mode::fallback);
}

TEST(Failsafe, SafeStopAtThePlantLimitsIsLatched) {
  Sim sim;
  sim.steps(5, true);
  EXPECT_EQ(sim.step(true, true, false, /*beyond=*/true), Mode::nominal);  // debounce 2
  EXPECT_EQ(sim.step(true, true, false, true), Mode::safe_stop);
  EXPECT_EQ(sim.steps(50, true), Mode::safe_stop);
}

TEST(Failsafe, HorizonTimingHoldsAcrossTheTickWrap) {
  // Start so that the counter wraps in the middle of the blackout.
  Sim sim(0xFFFFFFFFu - 5 * kPeriod);
  sim.step(true);
  EXPECT_EQ(sim.steps(10, false), Mode::bridging);
  EXPECT_LT(sim.now, 0x10000000u);  // the counter did wrap
  EXPECT_EQ(sim.step(false), Mode::fallback);
}

// A scripted run through every mode (bad samples, envelope excursions,
// recovery, the plant's limits), from one start state.
constexpr FailsafeState run_script(FailsafeState s) {
  const FailsafeConfig cfg = small_config();
  Tick now = 1000;
  for (int k = 0; k < 120; ++k) {
    FailsafeInputs in;
    in.sample_good = (k % 7) != 3 && !(k >= 20 && k < 45);  // isolated drops and one long blackout
    in.outside_envelope = k >= 60 && k < 66;
    in.inside_recovery = !in.outside_envelope;
    in.beyond_limits = k >= 100 && k < 103;
    now += kPeriod;
    s = failsafe_update(cfg, s, in, now);
  }
  return s;
}

bool same_state(const FailsafeState& a, const FailsafeState& b) {
  return a.mode == b.mode && a.last_good_tick == b.last_good_tick && a.had_good == b.had_good &&
         a.bad_streak == b.bad_streak && a.good_streak == b.good_streak && a.envelope_streak == b.envelope_streak &&
         a.limit_streak == b.limit_streak && a.settle_streak == b.settle_streak && a.stop_latched == b.stop_latched;
}

// Pure: the result depends on (config, state, inputs, now) only. Evaluated at
// compile time the script can touch no hidden state, so the run-time result
// must equal it, however many other updates (a different history) ran before,
// and the same call from two different histories gives the same state.
TEST(Failsafe, IsAPureFunctionOfItsInputs) {
  constexpr FailsafeState at_compile_time = run_script(failsafe_initial(1000));
  static_assert(at_compile_time.stop_latched, "the script reaches the latched safe stop");
  EXPECT_TRUE(same_state(run_script(failsafe_initial(1000)), at_compile_time));

  Sim other(77);  // a different history: a blackout into safe stop, then recovery
  other.steps(40, false);
  other.steps(20, true);
  EXPECT_TRUE(same_state(run_script(failsafe_initial(1000)), at_compile_time));

  FailsafeState s = failsafe_initial(0);
  s.bad_streak = 1;
  FailsafeInputs bad;  // sample_good = false: the second bad sample meets the debounce
  const FailsafeState first = failsafe_update(small_config(), s, bad, 5 * kPeriod);
  other.steps(3, false);
  const FailsafeState again = failsafe_update(small_config(), s, bad, 5 * kPeriod);
  EXPECT_TRUE(same_state(first, again));
  EXPECT_EQ(first.mode, Mode::bridging);
  EXPECT_EQ(s.bad_streak, 1) << "the previous state is an input, not modified";
}

}  // namespace
}  // namespace imbrt
