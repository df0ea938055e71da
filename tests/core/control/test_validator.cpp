// Each validation check on its own: a sample that violates exactly one
// condition gets exactly that verdict.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "core/plants/cartpole/runtime.hpp"

namespace imbrt {
using namespace cartpole;  // the plant these tests run
namespace {

constexpr Tick kNow = 1'000'000;

SensorSample sample(StateVector v, Tick stamp = kNow) {
  SensorSample s;
  s.present = true;
  s.stamp = stamp;
  s.value = v;
  return s;
}

struct ValidatorTest : ::testing::Test {
  ValidatorConfig cfg;
  SampleValidator v;
  StateVector base{0.1f, 0.2f, 0.01f, -0.05f};
  void SetUp() override {
    // One accepted sample so that rate and residual checks are armed.
    ASSERT_EQ(v.check(cfg, sample(base), base, 1, kNow).verdict, Verdict::good);
  }
  Verdict check(StateVector z, StateVector prediction, std::uint32_t gap = 1, Tick stamp = kNow) {
    return v.check(cfg, sample(z, stamp), prediction, gap, kNow).verdict;
  }
};

TEST_F(ValidatorTest, ConsistentSampleIsGood) {
  StateVector z{0.101f, 0.21f, 0.011f, -0.04f};
  EXPECT_EQ(check(z, z), Verdict::good);
}

// Latency compensation hands the validator the sample brought to now: the
// model checks and the accepted state use it, the sensor checks the raw one.
TEST_F(ValidatorTest, ResidualIsCheckedOnTheSampleBroughtToNow) {
  const StateVector raw{0.101f, 0.2f, 0.01f, -0.05f};
  StateVector now_value = raw;
  now_value[1] += 0.5f;  // far from the raw sample, equal to the prediction
  EXPECT_EQ(v.check(cfg, sample(raw), now_value, false, now_value, 1, kNow).verdict, Verdict::good);
  EXPECT_EQ(v.last_good()[1], now_value[1]);
  EXPECT_EQ(v.check(cfg, sample(raw), raw, false, now_value, 1, kNow).verdict, Verdict::residual);
}

TEST_F(ValidatorTest, SensorChecksUseTheRawSample) {
  StateVector raw = base;
  raw[0] = cfg.range_abs[0] * 2;  // beyond the sensor's range, however it propagates
  EXPECT_EQ(v.check(cfg, sample(raw), base, false, base, 1, kNow).verdict, Verdict::out_of_range);
  EXPECT_EQ(v.check(cfg, sample(base), base, true, base, 1, kNow).verdict, Verdict::stale);  // beyond the history
}

TEST_F(ValidatorTest, NothingArrivedIsMissing) {
  EXPECT_EQ(v.check(cfg, SensorSample{}, base, 1, kNow).verdict, Verdict::missing);
}

TEST_F(ValidatorTest, OldSampleIsStale) {
  StateVector z{0.101f, 0.2f, 0.01f, -0.05f};
  EXPECT_EQ(check(z, z, 1, kNow - cfg.max_age_ticks - 1), Verdict::stale);
  EXPECT_EQ(check(z, z, 1, kNow - cfg.max_age_ticks), Verdict::good);
}

TEST_F(ValidatorTest, StalenessIsJudgedAcrossTheTickWrap) {
  const Tick now = 0x00000100u;
  StateVector z{0.101f, 0.2f, 0.01f, -0.05f};
  EXPECT_EQ(v.check(cfg, sample(z, 0xFFFFFF00u), z, 1, now).verdict, Verdict::good);
  EXPECT_EQ(v.check(cfg, sample(z, now - cfg.max_age_ticks - 5), z, 1, now).verdict, Verdict::stale);
}

TEST_F(ValidatorTest, NanOrInfIsNonFinite) {
  StateVector z = base;
  z[2] = std::numeric_limits<float>::quiet_NaN();
  EXPECT_EQ(check(z, base), Verdict::non_finite);
  z[2] = std::numeric_limits<float>::infinity();
  EXPECT_EQ(check(z, base), Verdict::non_finite);
}

TEST_F(ValidatorTest, BeyondTheSensorRangeIsOutOfRange) {
  StateVector z = base;
  z[0] = cfg.range_abs[0] + 0.1f;
  EXPECT_EQ(check(z, z), Verdict::out_of_range);
}

TEST_F(ValidatorTest, ImplausibleJumpIsRate) {
  StateVector z = base;
  z[2] += cfg.max_step[2] * 1.5f;
  EXPECT_EQ(check(z, z), Verdict::rate);
}

TEST_F(ValidatorTest, RateBoundWidensWithTheGap) {
  StateVector z = base;
  z[2] += cfg.max_step[2] * 1.5f;
  EXPECT_EQ(check(z, z, 2), Verdict::good);
}

TEST_F(ValidatorTest, DisagreeingWithThePredictionIsResidual) {
  StateVector z{0.101f, 0.2f, 0.01f, -0.05f};
  StateVector prediction = z;
  prediction[3] += cfg.residual_abs[3] * 1.2f;
  EXPECT_EQ(check(z, prediction), Verdict::residual);
}

TEST_F(ValidatorTest, ResidualCheckCanBeSwitchedOff) {
  cfg.check_residual = false;
  StateVector z{0.101f, 0.2f, 0.01f, -0.05f};
  StateVector prediction = z;
  prediction[3] += cfg.residual_abs[3] * 1.2f;
  EXPECT_EQ(check(z, prediction), Verdict::good);
}

TEST_F(ValidatorTest, ResidualBoundWidensWithTheGap) {
  StateVector z{0.101f, 0.2f, 0.01f, -0.05f};
  StateVector prediction = z;
  prediction[3] += cfg.residual_abs[3] * 1.2f;
  EXPECT_EQ(check(z, prediction, 3), Verdict::good);
}

TEST_F(ValidatorTest, SmallResidualsOfConstantSignAddUpToAResidualRejection) {
  // Each step disagrees by 40 % of the one-step bound, always the same way:
  // a stuck or drifting channel. The leaky sum catches it within a few steps.
  const float offset = 0.4f * cfg.residual_abs[2];
  int rejected_at = -1;
  for (int k = 0; k < 30 && rejected_at < 0; ++k) {
    StateVector z{0.1f + 0.001f * k, 0.2f, 0.01f, -0.05f};
    StateVector prediction = z;
    prediction[2] += offset;
    if (check(z, prediction) == Verdict::residual) rejected_at = k;
  }
  EXPECT_GT(rejected_at, 0);
  EXPECT_LT(rejected_at, 15);
}

TEST_F(ValidatorTest, SmallResidualsOfAlternatingSignDoNotAddUp) {
  const float offset = 0.4f * cfg.residual_abs[2];
  for (int k = 0; k < 200; ++k) {
    StateVector z{0.1f + 0.001f * k, 0.2f, 0.01f, -0.05f};
    StateVector prediction = z;
    prediction[2] += k % 2 ? offset : -offset;
    EXPECT_EQ(check(z, prediction), Verdict::good) << k;
  }
}

TEST_F(ValidatorTest, RepeatedIdenticalSamplesAreFrozen) {
  StateVector z{0.101f, 0.2f, 0.01f, -0.05f};
  // The first identical run is counted from the first occurrence.
  for (int i = 1; i < cfg.frozen_samples; ++i) EXPECT_EQ(check(z, z), Verdict::good) << i;
  EXPECT_EQ(check(z, z), Verdict::frozen);
}

TEST_F(ValidatorTest, DisabledValidatorPassesEverythingThatArrives) {
  cfg.enabled = false;
  StateVector z = base;
  z[1] = std::numeric_limits<float>::quiet_NaN();
  EXPECT_EQ(check(z, base), Verdict::good);
  EXPECT_EQ(v.check(cfg, SensorSample{}, base, 1, kNow).verdict, Verdict::missing);
}

TEST_F(ValidatorTest, RejectedSampleDoesNotBecomeTheLastGood) {
  StateVector z = base;
  z[0] = std::numeric_limits<float>::quiet_NaN();
  check(z, base);
  EXPECT_EQ(v.last_good(), base);
}

}  // namespace
}  // namespace imbrt
