#pragma once
// Gymnasium's Pendulum-v1 (gymnasium/envs/classic_control/pendulum.py),
// step for step: same constants, same update order, double precision:
//
//   u        = clip(torque, −max_torque, max_torque)
//   cost     = angle_normalize(θ)² + 0.1 θ̇² + 0.001 u²      (the PRE-step state)
//   θ̇'      = clip(θ̇ + (3g/(2l) sin θ + 3/(m l²) u) dt, −max_speed, max_speed)
//   θ'       = θ + θ̇' dt                                     (semi-implicit Euler)
//   reward   = −cost; never terminates; truncated after 200 steps (TimeLimit)
//   reset    θ ~ U(−π, π), θ̇ ~ U(−1, 1)
//
// θ = 0 is upright; θ is not wrapped in the state (as in Gymnasium), only in
// the cost. The runtime sees Gymnasium's observation (cos θ, sin θ, θ̇)
// (core/plants/pendulum/profile.hpp says why). sin/cos are sim/det_math.hpp's,
// so a trajectory does not depend on the CPU; tests/sim/pendulum_test.cpp
// replays a trace of Gymnasium's own step (tests/data/
// pendulum_gymnasium_trace.csv): every step to ≤ 1e-12, whole episodes to
// ≤ 2e-9 (last-bit differences of sin and of FMA contraction compound).
//
// One deviation, on purpose: a non-finite action is zero torque (as for the
// cart-pole, clamp_action), where Gymnasium would carry the NaN into the state.
#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <random>

#include "sim/det_math.hpp"
#include "sim/episode_monitor.hpp"
#include "sim/plant_sim.hpp"

namespace imb::plant {

struct PendulumParams {
  double max_speed = 8.0;   // rad/s, |θ̇| is clipped to it
  double max_torque = 2.0;  // N·m; the runtime's action 1 is this torque
  double dt = 0.05;         // s per step
  double g = 10.0;
  double m = 1.0;
  double l = 1.0;
  int max_steps = 200;                          // TimeLimit (truncation, not a terminal state)
  double reset_theta = std::numbers::pi;        // reset: θ uniform in [−r, r)
  double reset_theta_dot = 1.0;                 // reset: θ̇ uniform in [−r, r)
};

struct PendulumState {
  double theta = 0, theta_dot = 0;  // rad (0 = upright, not wrapped), rad/s
};

// Gymnasium's angle_normalize, ((x + π) mod 2π) − π with Python's (numpy's)
// floored modulo: the result takes the sign of the divisor.
inline double angle_normalize(double x) {
  constexpr double kTwoPi = 2 * std::numbers::pi;
  double r = std::fmod(x + std::numbers::pi, kTwoPi);
  if (r < 0) r += kTwoPi;
  else if (r == 0) r = 0.0;  // a zero remainder is +0 for a positive divisor
  return r - std::numbers::pi;
}

struct PendulumTransition {
  PendulumState next;
  double reward;  // −cost of the pre-step state and the clipped torque
  double torque;  // the torque applied, after clipping
};

// Gymnasium's PendulumEnv.step for a torque in N·m, in its operation order.
inline PendulumTransition pendulum_step(const PendulumParams& p, const PendulumState& s, double torque) {
  const double u = std::fmin(std::fmax(torque, -p.max_torque), p.max_torque);  // np.clip
  const double th_norm = angle_normalize(s.theta);
  const double costs = th_norm * th_norm + 0.1 * (s.theta_dot * s.theta_dot) + 0.001 * (u * u);
  double newthdot = s.theta_dot + (3 * p.g / (2 * p.l) * det::sin(s.theta) + 3.0 / (p.m * (p.l * p.l)) * u) * p.dt;
  newthdot = std::fmin(std::fmax(newthdot, -p.max_speed), p.max_speed);
  const double newth = s.theta + newthdot * p.dt;
  return {{newth, newthdot}, -costs, u};
}

struct PendulumMonitor;

class Pendulum {
 public:
  using Params = PendulumParams;
  using State = PendulumState;
  using Monitor = PendulumMonitor;  // survival of a swing-up and hold (below)
  static constexpr int kObservationDim = 3;
  // Gymnasium's observation, in double: (cos θ, sin θ, θ̇).
  static std::array<double, 3> observe(const PendulumState& s) {
    return {det::cos(s.theta), det::sin(s.theta), s.theta_dot};
  }

  explicit Pendulum(const PendulumParams& params = {}) : params_(params) {}

  const PendulumState& reset(std::mt19937_64& rng) {
    // Fixed evaluation order (θ, then θ̇) for determinism.
    std::uniform_real_distribution<double> angle(-params_.reset_theta, params_.reset_theta);
    std::uniform_real_distribution<double> rate(-params_.reset_theta_dot, params_.reset_theta_dot);
    PendulumState s;
    s.theta = angle(rng);
    s.theta_dot = rate(rng);
    return reset(s);
  }

  const PendulumState& reset(const PendulumState& s) {
    state_ = s;
    steps_ = 0;
    done_ = false;
    return state_;
  }

  // `action` in [−1, 1] (clamp_action): torque = max_torque · action.
  StepResult step(double action) {
    const PendulumTransition t = pendulum_step(params_, state_, params_.max_torque * clamp_action(action));
    state_ = t.next;
    ++steps_;
    const bool truncated = steps_ >= params_.max_steps;
    done_ = truncated;
    return {t.reward, false, truncated};
  }

  const PendulumState& state() const { return state_; }
  const PendulumParams& params() const { return params_; }
  int steps() const { return steps_; }  // steps since the last reset
  bool done() const { return done_; }

 private:
  PendulumParams params_;
  PendulumState state_{};
  int steps_ = 0;
  bool done_ = false;
};

// Survival for a swing-up plant (sim/episode_monitor.hpp): the pendulum must
// get up — the wrapped angle within kUpRad of upright, the runtime's recovery
// box — and, once up, stay up: leaving kFallRad ends the episode as a fall.
// kFallRad lies beyond the largest angle full torque can hold against gravity
// (3/(m l²)·u = 3g/(2l)·sin θ: sin θ = 0.4, 0.41 rad), so a fall is a real loss
// of the pendulum, not a wobble. An episode that never gets up fails at its
// end. Reported: the worst |θ| once up, and the steps it took to get up (all
// the episode's, when it never did).
struct PendulumMonitor {
  static constexpr double kUpRad = 0.2;
  static constexpr double kFallRad = 0.5;
  static constexpr std::array<ReportedValue, 2> kReported{
      {{"abs_theta_up", "|θ| once up", "rad", 3}, {"swing_up_steps", "steps to get up", "steps", 0}}};
  static constexpr std::array<PlotChannel, 2> kPlotChannels{{{1, ""}, {2, "rad/s"}}};  // sin θ, θ̇
  static constexpr const char* kSurvival = "the pendulum up (|θ| ≤ 0.2 rad) and, once up, never beyond |θ| = 0.5 rad";

  explicit PendulumMonitor(const PendulumParams&) {}
  bool failed(const StepResult&, const PendulumState& s) {
    ++steps_;
    const double angle = std::fabs(angle_normalize(s.theta));
    if (!up_) {
      worst_[1] = steps_;
      up_ = angle <= kUpRad;
    }
    if (up_) worst_[0] = std::max(worst_[0], angle);
    fell_ = fell_ || (up_ && angle > kFallRad);
    return fell_;
  }
  bool survived() const { return up_ && !fell_; }
  const std::array<double, 2>& worst() const { return worst_; }

 private:
  std::array<double, 2> worst_{0.0, 0.0};
  int steps_ = 0;
  bool up_ = false;
  bool fell_ = false;
};

static_assert(SimulatedPlant<Pendulum>);
static_assert(MonitoredSimulation<Pendulum>);

// The pendulum as a training task (the contract: PlantTask, sim/plant_sim.hpp).
struct PendulumTask {
  using Sim = Pendulum;
  using Obs = std::array<double, 3>;
  static constexpr bool kHasFriction = false;
  static constexpr bool kShapes = false;
  static PendulumParams make_params(int max_steps, double) {
    PendulumParams p;
    p.max_steps = max_steps;
    return p;
  }
  // Gymnasium's reward of the pre-step observation and the applied torque;
  // the angle from (cos θ, sin θ), so a VE's predicted observation scores too.
  static double score(const PendulumParams& p, const Obs& s, double action, const Obs&, const RewardShaping&) {
    const double th = det::atan2(s[1], s[0]);
    const double u = p.max_torque * clamp_action(action);
    return -(th * th + 0.1 * (s[2] * s[2]) + 0.001 * (u * u));
  }
  static bool failed(const PendulumParams&, const Obs&) { return false; }  // never terminates
  static double failure_score(const PendulumParams& p, const RewardShaping&) {
    return -(std::numbers::pi * std::numbers::pi + 0.1 * p.max_speed * p.max_speed +
             0.001 * p.max_torque * p.max_torque);  // the worst cost of a step
  }
  // Every episode lasts max_steps: the return is what avg40, PT and the gate compare.
  static double episode_measure(int, double score) { return score; }

  // Survival, the one definition (docs/trainer.md, "The pendulum"): the
  // pendulum gets within kCaptureRad of upright by half the episode and,
  // once there, never leaves kBandRad of upright until the episode ends.
  static constexpr double kCaptureRad = 0.2;
  static constexpr double kBandRad = 0.5;
  struct Survival {
    int step = 0, captured_at = -1;
    bool left_band = false;
    void on_state(const PendulumParams&, const PendulumState& s) {
      const double th = std::abs(angle_normalize(s.theta));
      if (captured_at < 0 && th <= kCaptureRad) captured_at = step;
      else if (captured_at >= 0 && th > kBandRad) left_band = true;
      ++step;
    }
    bool survived(const PendulumParams& p, int) const {
      return captured_at >= 0 && captured_at <= p.max_steps / 2 && !left_band;
    }
  };

  // LQR coordinates (θ, θ̇), upright = 0; the fallback sees (cos θ, sin θ, θ̇)
  // and uses sin θ for θ (equal to first order near upright).
  static constexpr int kLqrDim = 2;
  static std::array<double, 2> lqr_step(const PendulumParams& p, const std::array<double, 2>& x, double action) {
    const PendulumState n = pendulum_step(p, {x[0], x[1]}, p.max_torque * action).next;
    return {n.theta, n.theta_dot};
  }
  static Obs fallback_weights(const std::array<double, 2>& k) { return {0.0, -k[0], -k[1]}; }
  static double action_scale(const PendulumParams& p) { return p.max_torque; }  // N·m per unit action
  static double angle(const PendulumState& s) { return angle_normalize(s.theta); }
  static constexpr bool kHasPosition = false;
  static double position(const PendulumState&) { return 0.0; }
  // The trainer's defaults for this plant (docs/trainer.md gives the reasons).
  static constexpr std::array<float, 3> kDefaultObsScale{1.0f, 1.0f, 8.0f};
  static constexpr std::array<float, 3> kDefaultDeltaScale{10.0f, 10.0f, 3.0f};
  static constexpr std::array<double, 2> kDefaultLqrQ{10.0, 1.0};
  static constexpr double kDefaultLqrR = 1.0;
  static constexpr double kDefaultArmScore = -400;     // return of one episode
  static constexpr double kDefaultPtThreshold = -200;  // avg40 return
  // `imb report` (sim/plant_sim.hpp): training returns carry exploration
  // noise; the goal is the checkpoint tests' noise-free mean return.
  struct Report {
    static constexpr const char* kName = "Pendulum";
    static constexpr const char* kMeasure = "return";
    static constexpr std::array<int, 3> kLevels{-800, -400, -200};
    static constexpr std::array<int, 1> kTestLevels{-200};
    static constexpr const char* kSurvived = "survived";
    static constexpr const char* kReference =
        "Issue 21's goal: an IMB variant reaches a mean return of at least -200 over 100 noise-free test episodes "
        "(Gymnasium's reset distribution) on 6/6 seeds with at most a third of the real steps `ddpg` needs for "
        "the same level (the checkpoint tests below).";
  };
};
static_assert(PlantTask<PendulumTask>);

// The firmware's closed loop on the chip (targets/mps2/fw_control_loop.cpp,
// through the generated firmware_simulation.hpp): the simulation and the
// state its one episode starts from, hanging nearly still (a swing-up first).
namespace firmware_demo::pendulum {
using Simulation = Pendulum;
inline constexpr PendulumState kStart{3.0, 0.0};
}  // namespace firmware_demo::pendulum

}  // namespace imb::plant
