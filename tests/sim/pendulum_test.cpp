// sim/pendulum.hpp against a trace of Gymnasium's own Pendulum-v1 step
// (tests/data/pendulum_gymnasium_trace.csv, made by
// scripts/make_pendulum_trace.py): every step from the trace's state, every
// episode rolled out from its reset state, and the reset distribution.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <numbers>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "core/plants/pendulum/profile.hpp"
#include "sim/pendulum.hpp"

namespace {

using imb::plant::Pendulum;
using imb::plant::PendulumParams;
using imb::plant::PendulumState;

struct TraceRow {
  int episode = 0, step = 0;
  double theta = 0, theta_dot = 0, torque = 0, reward = 0, theta_next = 0, theta_dot_next = 0;
};

std::vector<TraceRow> read_trace() {
  const std::string path = std::string(IMB_TEST_DATA_DIR) + "/pendulum_gymnasium_trace.csv";
  std::ifstream in(path);
  EXPECT_TRUE(in) << path;
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line, "episode,step,theta,theta_dot,torque,reward,theta_next,theta_dot_next");
  std::vector<TraceRow> rows;
  while (std::getline(in, line)) {
    TraceRow r;
    const int n = std::sscanf(line.c_str(), "%d,%d,%lf,%lf,%lf,%lf,%lf,%lf", &r.episode, &r.step, &r.theta,
                              &r.theta_dot, &r.torque, &r.reward, &r.theta_next, &r.theta_dot_next);
    EXPECT_EQ(n, 8) << line;
    rows.push_back(r);
  }
  return rows;
}

constexpr double kTolerance = 1e-12;

TEST(PendulumGymnasium, TraceCoversClippingAndWrapping) {
  const std::vector<TraceRow> rows = read_trace();
  ASSERT_GE(rows.size(), 3000u);
  int torque_clipped = 0, speed_clipped = 0, wrapped = 0;
  for (const TraceRow& r : rows) {
    torque_clipped += std::fabs(r.torque) > 2.0;
    speed_clipped += std::fabs(r.theta_dot_next) == 8.0;
    wrapped += std::fabs(r.theta) > std::numbers::pi;
  }
  EXPECT_GT(torque_clipped, 100);
  EXPECT_GT(speed_clipped, 100);
  EXPECT_GT(wrapped, 100);
}

TEST(PendulumGymnasium, EveryStepMatchesFromTheTracesState) {
  const PendulumParams p;
  double worst = 0;
  for (const TraceRow& r : read_trace()) {
    const auto t = imb::plant::pendulum_step(p, {r.theta, r.theta_dot}, r.torque);
    const double err = std::fmax(std::fmax(std::fabs(t.next.theta - r.theta_next),
                                           std::fabs(t.next.theta_dot - r.theta_dot_next)),
                                 std::fabs(t.reward - r.reward));
    ASSERT_LE(err, kTolerance) << "episode " << r.episode << " step " << r.step;
    EXPECT_LE(std::fabs(t.torque), p.max_torque);
    worst = std::fmax(worst, err);
  }
  std::printf("worst one-step difference from Gymnasium: %.3g\n", worst);
}

// Through the class the runtime's tools drive (action in [−1, 1], ±1 = ±2 N·m,
// so a torque beyond 2 N·m is an action beyond 1, clamped), whole episodes
// from their reset states. Here differences compound: numpy's sin and
// det::sin differ in the last bit on about one step in seven, the compiler
// may fuse a multiply-add (FMA, x86-64-v3) where numpy rounds twice, and the
// pendulum amplifies both near upright. Measured in episode 7 (random
// torques of ±50 N·m, clipped to ±2), the worst: state 1.2e-10, reward
// 4.3e-10 with FMA (preset host); 1.1e-11, 3.7e-11 without; every other
// episode ≤ 5e-13, 1.5e-12. The bound leaves about five times the worst.
constexpr double kRolloutTolerance = 2e-9;
TEST(PendulumGymnasium, WholeEpisodesRollOutAsInGymnasium) {
  const std::vector<TraceRow> rows = read_trace();
  Pendulum plant;
  double worst = 0;
  for (const TraceRow& r : rows) {
    if (r.step == 0) {
      plant.reset(PendulumState{r.theta, r.theta_dot});
    } else {
      ASSERT_LE(std::fabs(plant.state().theta - r.theta), kRolloutTolerance) << r.episode << "/" << r.step;
      ASSERT_LE(std::fabs(plant.state().theta_dot - r.theta_dot), kRolloutTolerance) << r.episode << "/" << r.step;
    }
    const imb::plant::StepResult sr = plant.step(r.torque / plant.params().max_torque);
    ASSERT_LE(std::fabs(sr.reward - r.reward), kRolloutTolerance) << r.episode << "/" << r.step;
    EXPECT_FALSE(sr.terminated);
    EXPECT_EQ(sr.truncated, r.step == plant.params().max_steps - 1) << r.step;
    worst = std::fmax(worst, std::fmax(std::fabs(plant.state().theta - r.theta_next),
                                       std::fabs(plant.state().theta_dot - r.theta_dot_next)));
  }
  std::printf("worst rolled-out state difference from Gymnasium: %.3g\n", worst);
  EXPECT_LE(worst, kRolloutTolerance);
}

TEST(PendulumGymnasium, AngleNormalizeIsPythonsFlooredModulo) {
  using imb::plant::angle_normalize;
  constexpr double pi = std::numbers::pi;
  EXPECT_EQ(angle_normalize(0.0), 0.0);
  EXPECT_EQ(angle_normalize(pi), -pi);   // (2π mod 2π) − π
  EXPECT_EQ(angle_normalize(-pi), -pi);
  EXPECT_NEAR(angle_normalize(-0.5), -0.5, 1e-15);
  EXPECT_NEAR(angle_normalize(2 * pi + 0.5), 0.5, 1e-14);
  EXPECT_NEAR(angle_normalize(-3 * pi - 0.5), pi - 0.5, 1e-14);  // C's fmod would give −π − 0.5
}

TEST(Pendulum, ResetIsGymnasiumsDistributionAndDeterministic) {
  Pendulum a, b;
  std::mt19937_64 ra(7), rb(7);
  double lo_theta = 10, hi_theta = -10, lo_rate = 10, hi_rate = -10;
  for (int i = 0; i < 20000; ++i) {
    const PendulumState s = a.reset(ra);
    const PendulumState t = b.reset(rb);
    ASSERT_EQ(s.theta, t.theta);
    ASSERT_EQ(s.theta_dot, t.theta_dot);
    lo_theta = std::fmin(lo_theta, s.theta), hi_theta = std::fmax(hi_theta, s.theta);
    lo_rate = std::fmin(lo_rate, s.theta_dot), hi_rate = std::fmax(hi_rate, s.theta_dot);
  }
  EXPECT_GE(lo_theta, -std::numbers::pi);
  EXPECT_LT(hi_theta, std::numbers::pi);
  EXPECT_LT(lo_theta, -3.1);
  EXPECT_GT(hi_theta, 3.1);
  EXPECT_GE(lo_rate, -1.0);
  EXPECT_LT(hi_rate, 1.0);
  EXPECT_LT(lo_rate, -0.99);
  EXPECT_GT(hi_rate, 0.99);
}

TEST(Pendulum, NonFiniteActionIsZeroTorque) {
  Pendulum nan_plant, zero_plant;
  nan_plant.reset(PendulumState{0.3, -0.2});
  zero_plant.reset(PendulumState{0.3, -0.2});
  const auto a = nan_plant.step(std::nan(""));
  const auto b = zero_plant.step(0.0);
  EXPECT_EQ(nan_plant.state().theta, zero_plant.state().theta);
  EXPECT_EQ(nan_plant.state().theta_dot, zero_plant.state().theta_dot);
  EXPECT_EQ(a.reward, b.reward);
}

TEST(Pendulum, ObservationIsTheProfilesChannels) {
  using Profile = imbrt::pendulum::Profile;
  static_assert(imb::plant::SimulationOf<Pendulum, Profile>);
  const Profile::State up = imb::plant::runtime_state<Profile, Pendulum>(PendulumState{0.0, 0.0});
  EXPECT_EQ(up, Profile::kEquilibrium);
  const Profile::State s = imb::plant::runtime_state<Profile, Pendulum>(PendulumState{1.0, -2.5});
  EXPECT_FLOAT_EQ(s[Profile::kCosTheta], static_cast<float>(std::cos(1.0)));
  EXPECT_FLOAT_EQ(s[Profile::kSinTheta], static_cast<float>(std::sin(1.0)));
  EXPECT_EQ(s[Profile::kThetaDot], -2.5f);
  EXPECT_EQ(Profile::kControlPeriodUs, static_cast<std::uint32_t>(PendulumParams{}.dt * 1e6 + 0.5));
  EXPECT_EQ(Profile::kActionScale, static_cast<float>(PendulumParams{}.max_torque));
}

}  // namespace
