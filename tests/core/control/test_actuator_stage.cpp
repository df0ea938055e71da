#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "core/control/actuator_stage.hpp"

namespace imbrt {
namespace {

TEST(ActuatorStage, PassesAnOrdinaryCommand) {
  const ActuatorOutput out = shape_command({}, 0.3f, 0.1f);
  EXPECT_FLOAT_EQ(out.command, 0.3f);
  EXPECT_FALSE(out.sanitised || out.clamped || out.rate_limited);
}

TEST(ActuatorStage, ClampsToTheRange) {
  ActuatorConfig cfg;
  cfg.max_delta = 10;
  const ActuatorOutput out = shape_command(cfg, 3.0f, 0.9f);
  EXPECT_FLOAT_EQ(out.command, 1.0f);
  EXPECT_TRUE(out.clamped);
}

TEST(ActuatorStage, LimitsTheRateOfChange) {
  ActuatorConfig cfg;
  cfg.max_delta = 0.2f;
  const ActuatorOutput out = shape_command(cfg, -1.0f, 0.5f);
  EXPECT_FLOAT_EQ(out.command, 0.3f);
  EXPECT_TRUE(out.rate_limited);
}

TEST(ActuatorStage, NonFiniteRequestsHoldThePreviousCommand) {
  for (float bad : {std::numeric_limits<float>::quiet_NaN(), std::numeric_limits<float>::infinity(),
                    -std::numeric_limits<float>::infinity()}) {
    const ActuatorOutput out = shape_command({}, bad, 0.25f);
    EXPECT_TRUE(out.sanitised);
    EXPECT_FLOAT_EQ(out.command, 0.25f);
  }
}

TEST(ActuatorStage, NonFinitePreviousCommandStillYieldsAFiniteOne) {
  const ActuatorOutput out = shape_command({}, std::numeric_limits<float>::quiet_NaN(),
                                           std::numeric_limits<float>::quiet_NaN());
  EXPECT_TRUE(std::isfinite(out.command));
}

}  // namespace
}  // namespace imbrt
