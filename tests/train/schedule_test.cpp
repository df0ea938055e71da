// SR eq. (8) at chosen points and the PT state machine's exact conditions.
#include <gtest/gtest.h>

#include <cmath>

#include "tools/train/schedule.hpp"

namespace {

using namespace imb::train;

double eq8(double psi, double eta, double lo, double hi, double n) {
  return psi * (std::tanh(eta * (n - lo)) - std::tanh(eta * (n - hi))) / 2.0;
}

TEST(SimulationRate, Eq8AtThePapersFig2Points) {
  SrParams p;  // variable, psi 0.6, eta 0.1, EPmin 50, EPmax 150
  for (int n : {0, 50, 100, 150, 300}) EXPECT_DOUBLE_EQ(simulation_rate(p, n), eq8(0.6, 0.1, 50, 150, n));
  EXPECT_LT(simulation_rate(p, 0), 1e-3);                    // starts near zero
  EXPECT_NEAR(simulation_rate(p, 50), 0.3, 1e-4);            // half height at EPmin
  EXPECT_NEAR(simulation_rate(p, 100), 0.6, 1e-3);           // maximum between the bounds
  EXPECT_NEAR(simulation_rate(p, 150), 0.3, 1e-4);           // half height at EPmax
  EXPECT_LT(simulation_rate(p, 300), 1e-6);                  // back to zero
  EXPECT_GT(simulation_rate(p, 100), simulation_rate(p, 60));
}

TEST(SimulationRate, ConstantAndNone) {
  SrParams p;
  p.kind = SrKind::constant;
  p.constant = 0.2;
  EXPECT_EQ(simulation_rate(p, 0), 0.2);
  EXPECT_EQ(simulation_rate(p, 400), 0.2);
  p.kind = SrKind::none;
  EXPECT_EQ(simulation_rate(p, 100), 0.0);
}

TEST(SimulationRate, ErrorLevelIsLogLinearBetweenBadAndGood) {
  EXPECT_EQ(error_level(1e-4, 1e-4, 1e-2), 1.0);
  EXPECT_EQ(error_level(1e-6, 1e-4, 1e-2), 1.0);
  EXPECT_EQ(error_level(1e-2, 1e-4, 1e-2), 0.0);
  EXPECT_EQ(error_level(1.0, 1e-4, 1e-2), 0.0);
  EXPECT_NEAR(error_level(1e-3, 1e-4, 1e-2), 0.5, 1e-12);  // the geometric middle
  EXPECT_EQ(error_level(std::nan(""), 1e-4, 1e-2), 0.0);   // no error measured yet
}

// Gated on the error, the rise no longer waits for EPmin: a good VE at episode
// 10 gives almost psi, an untrained one 0; the fall after EPmax stays.
TEST(SimulationRate, ErrorGatedRisesWithTheVesErrorNotTheEpisodeCount) {
  SrParams p;
  p.error_gated = true;
  EXPECT_NEAR(simulation_rate(p, 10, 1.0), 0.6, 1e-6);
  EXPECT_LT(simulation_rate(SrParams{}, 10, 1.0), 0.02);  // eq. (8) alone: ~0.011 at episode 30
  EXPECT_EQ(simulation_rate(p, 10, 0.0), 0.0);
  EXPECT_NEAR(simulation_rate(p, 10, 0.5), 0.3, 1e-6);
  EXPECT_NEAR(simulation_rate(p, 150, 1.0), 0.3, 1e-6);    // half height at EPmax
  EXPECT_LT(simulation_rate(p, 300, 1.0), 1e-3);
  p.kind = SrKind::constant;
  EXPECT_EQ(simulation_rate(p, 10, 0.0), p.constant);      // the gate belongs to eq. (8)
}

TEST(PerformanceThreshold, ArmsOnlyAboveThenSwitchesOnlyBelow) {
  PtParams p;
  p.enabled = true;
  p.threshold = 1100;
  PerformanceThreshold pt(p);
  pt.on_real_episode(900);
  EXPECT_EQ(pt.mode(), PtMode::off);  // never above yet: a low average is not a fall
  pt.on_real_episode(1100);
  EXPECT_EQ(pt.mode(), PtMode::off);  // "exceeded" is strict
  pt.on_real_episode(1100.5);
  EXPECT_EQ(pt.mode(), PtMode::armed);
  pt.on_real_episode(1100);
  EXPECT_EQ(pt.mode(), PtMode::armed);  // "below" is strict
  pt.on_real_episode(1099.9);
  EXPECT_EQ(pt.mode(), PtMode::ve_training);
  EXPECT_EQ(pt.entries(), 1);
}

TEST(PerformanceThreshold, ReturnsAfterConsecutiveFullSimulatedEpisodes) {
  PtParams p;
  p.enabled = true;
  p.exit_consecutive = 3;
  p.max_sim_episodes = 100;
  PerformanceThreshold pt(p);
  pt.on_real_episode(2000);
  pt.on_real_episode(500);
  ASSERT_EQ(pt.mode(), PtMode::ve_training);
  pt.on_real_episode(2000);  // real episodes do not end VE training
  EXPECT_EQ(pt.mode(), PtMode::ve_training);
  pt.on_sim_episode(true);
  pt.on_sim_episode(true);
  pt.on_sim_episode(false);  // the streak restarts
  pt.on_sim_episode(true);
  pt.on_sim_episode(true);
  EXPECT_EQ(pt.mode(), PtMode::ve_training);
  pt.on_sim_episode(true);
  EXPECT_EQ(pt.mode(), PtMode::off);
  // Edge-triggered: the still-low average does not re-enter; re-arms above.
  pt.on_real_episode(500);
  EXPECT_EQ(pt.mode(), PtMode::off);
  pt.on_real_episode(1500);
  EXPECT_EQ(pt.mode(), PtMode::armed);
  pt.on_real_episode(1000);
  EXPECT_EQ(pt.mode(), PtMode::ve_training);
  EXPECT_EQ(pt.entries(), 2);
}

TEST(PerformanceThreshold, GuardReturnsAfterMaxSimulatedEpisodes) {
  PtParams p;
  p.enabled = true;
  p.max_sim_episodes = 4;
  PerformanceThreshold pt(p);
  pt.on_real_episode(2000);
  pt.on_real_episode(10);
  for (int i = 0; i < 3; ++i) {
    pt.on_sim_episode(false);
    EXPECT_EQ(pt.mode(), PtMode::ve_training);
  }
  pt.on_sim_episode(false);
  EXPECT_EQ(pt.mode(), PtMode::off);
}

TEST(PerformanceThreshold, DisabledNeverSwitches) {
  PerformanceThreshold pt(PtParams{});
  pt.on_real_episode(2000);
  pt.on_real_episode(0);
  EXPECT_EQ(pt.mode(), PtMode::off);
}

}  // namespace
