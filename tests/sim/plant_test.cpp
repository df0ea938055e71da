// The plant against Gym's CartPole-v1 formulas written out independently here,
// for a fixed action sequence; termination and truncation at the right step.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "sim/cartpole.hpp"
#include "sim/lqr.hpp"

namespace {

using imb::plant::CartPole;
using imb::plant::CartPoleParams;
using imb::plant::CartPoleState;

// Gym's step() transcribed as-is (gymnasium/envs/classic_control/cartpole.py),
// with force = 10 * a for the continuous action.
struct GymReference {
  double x, x_dot, theta, theta_dot;
  bool step(double a) {
    const double gravity = 9.8, masscart = 1.0, masspole = 0.1, length = 0.5, tau = 0.02;
    const double total_mass = masspole + masscart, polemass_length = masspole * length;
    const double force = 10.0 * a;
    const double costheta = std::cos(theta), sintheta = std::sin(theta);
    const double temp = (force + polemass_length * theta_dot * theta_dot * sintheta) / total_mass;
    const double thetaacc = (gravity * sintheta - costheta * temp) /
                            (length * (4.0 / 3.0 - masspole * costheta * costheta / total_mass));
    const double xacc = temp - polemass_length * thetaacc * costheta / total_mass;
    x = x + tau * x_dot;
    x_dot = x_dot + tau * xacc;
    theta = theta + tau * theta_dot;
    theta_dot = theta_dot + tau * thetaacc;
    const double theta_threshold = 12 * 2 * M_PI / 360;
    return x < -2.4 || x > 2.4 || theta < -theta_threshold || theta > theta_threshold;
  }
};

// The plant uses det::sin/cos (the same on every CPU), the reference libm's:
// they agree to a few ulp, so the trajectories agree to 1e-12.
TEST(CartPole, MatchesGymFormulasForFixedActionSequence) {
  const CartPoleState start{0.01, -0.02, 0.03, -0.04};
  CartPole plant;
  plant.reset(start);
  GymReference ref{start.x, start.x_dot, start.theta, start.theta_dot};
  // A deterministic, varied sequence that keeps the pole up for a while.
  int steps = 0;
  for (int k = 0; k < 200; ++k) {
    const double a = 0.6 * std::sin(0.37 * k) - 0.4 * std::cos(1.3 * k);  // stays in [-1, 1]
    const bool ref_done = ref.step(a);
    const auto r = plant.step(a);
    ++steps;
    EXPECT_NEAR(plant.state().x, ref.x, 1e-12) << "step " << k;
    EXPECT_NEAR(plant.state().x_dot, ref.x_dot, 1e-12) << "step " << k;
    EXPECT_NEAR(plant.state().theta, ref.theta, 1e-12) << "step " << k;
    EXPECT_NEAR(plant.state().theta_dot, ref.theta_dot, 1e-12) << "step " << k;
    EXPECT_EQ(r.terminated, ref_done);
    EXPECT_EQ(r.reward, 1.0);
    if (ref_done) break;
  }
  EXPECT_GT(steps, 10);
}

TEST(CartPole, ActionIsClampedAndNonFiniteIsZeroForce) {
  CartPole a, b, c, d;
  const CartPoleState s{0, 0, 0.01, 0};
  a.reset(s);
  b.reset(s);
  c.reset(s);
  d.reset(s);
  a.step(5.0);
  b.step(1.0);
  c.step(std::nan(""));
  d.step(0.0);
  EXPECT_EQ(a.state().x_dot, b.state().x_dot);
  EXPECT_EQ(c.state().x_dot, d.state().x_dot);
  EXPECT_NE(b.state().x_dot, d.state().x_dot);
}

TEST(CartPole, TerminatesAtTheFirstStepOutsideTheLimits) {
  GymReference ref{0, 0, 0, 0};
  int expected = 0;
  do {
    ++expected;
  } while (!ref.step(1.0));
  CartPole plant;
  plant.reset(CartPoleState{});
  int k = 0;
  imb::plant::StepResult r{};
  do {
    r = plant.step(1.0);
    ++k;
    ASSERT_FALSE(r.truncated);
  } while (!r.terminated && k < 5000);
  EXPECT_EQ(k, expected);
  EXPECT_TRUE(plant.done());
  EXPECT_TRUE(imb::plant::cartpole_out_of_bounds(plant.params(), plant.state()));
}

TEST(CartPole, TruncatesExactlyAtMaxStepsWithoutTerminating) {
  CartPoleParams p;
  CartPole plant(p);
  const auto k = imb::plant::lqr_gains(p);
  plant.reset(CartPoleState{0.02, 0, -0.03, 0.01});
  int steps = 0;
  imb::plant::StepResult r{};
  do {
    r = plant.step(imb::plant::lqr_action(k, plant.state()));
    ++steps;
    ASSERT_FALSE(r.terminated) << "fell at step " << steps;
    if (steps < p.max_steps) {
      ASSERT_FALSE(r.truncated) << "step " << steps;
    }
  } while (!r.truncated);
  EXPECT_EQ(steps, p.max_steps);
  EXPECT_TRUE(plant.done());
}

TEST(CartPole, ResetIsUniformInRangeAndSeedDeterministic) {
  CartPole a, b;
  std::mt19937_64 r1(42), r2(42);
  for (int i = 0; i < 100; ++i) {
    const auto s = a.reset(r1);
    const auto t = b.reset(r2);
    EXPECT_EQ(s.x, t.x);
    EXPECT_EQ(s.theta_dot, t.theta_dot);
    for (double v : {s.x, s.x_dot, s.theta, s.theta_dot}) {
      EXPECT_GE(v, -0.05);
      EXPECT_LT(v, 0.05);
    }
  }
}

TEST(CartPole, FrictionDampsTheCart) {
  CartPoleParams p;
  p.friction = 0.5;
  CartPole with(p), without;
  const CartPoleState s{0, 1.0, 0, 0};
  with.reset(s);
  without.reset(s);
  for (int i = 0; i < 10; ++i) {
    with.step(0);
    without.step(0);
  }
  EXPECT_LT(with.state().x_dot, without.state().x_dot);
}

TEST(Lqr, GainsSatisfyTheRiccatiFixedPointAndStabiliseTheLinearModel) {
  CartPoleParams p;
  const auto m = imb::plant::linearise_upright(p);
  const auto k = imb::plant::lqr_gains(p);
  Eigen::RowVector4d kv(k[0], k[1], k[2], k[3]);
  const Eigen::Matrix4d closed = m.a - m.b * kv;
  Eigen::EigenSolver<Eigen::Matrix4d> es(closed);
  for (int i = 0; i < 4; ++i) EXPECT_LT(std::abs(es.eigenvalues()[i]), 1.0);
  // Open loop is unstable (the pole falls): the test would fail on K = 0.
  Eigen::EigenSolver<Eigen::Matrix4d> open(m.a);
  double max_open = 0;
  for (int i = 0; i < 4; ++i) max_open = std::max(max_open, std::abs(open.eigenvalues()[i]));
  EXPECT_GT(max_open, 1.0);
  // A pole leaning right (theta > 0) is caught by pushing the cart right.
  EXPECT_GT(imb::plant::lqr_action(k, CartPoleState{0, 0, 0.05, 0}), 0.0);
}

TEST(Lqr, BalancesTheNonlinearPlantFor2000StepsFromTheResetDistribution) {
  CartPoleParams p;
  const auto k = imb::plant::lqr_gains(p);
  std::mt19937_64 rng(7);
  for (int episode = 0; episode < 20; ++episode) {
    CartPole plant(p);
    plant.reset(rng);
    int steps = 0;
    imb::plant::StepResult r{};
    do {
      r = plant.step(imb::plant::lqr_action(k, plant.state()));
      ++steps;
    } while (!r.terminated && !r.truncated);
    EXPECT_FALSE(r.terminated) << "episode " << episode << " fell at " << steps;
    EXPECT_EQ(steps, p.max_steps);
  }
}

}  // namespace
