#pragma once
// Cart-pole plant of the IMB-DDPG paper (eqs. 9-10) in Gym's formulation.
// With friction == 0 it reproduces Gymnasium's CartPole-v1 step for step:
// same constants, same explicit-Euler order (positions advance with the OLD
// velocities), double precision, reset uniform in [-0.05, 0.05).
// The continuous action a in [-1, 1] maps to force = force_mag * a.
// Header-only so that the trainer, the fault-injection target and tests can
// all use it without another library.
#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <random>

#include "sim/det_math.hpp"
#include "sim/episode_monitor.hpp"
#include "sim/plant_sim.hpp"

namespace imb::plant {

struct CartPoleParams {
  double gravity = 9.8;
  double mass_cart = 1.0;
  double mass_pole = 0.1;
  double half_length = 0.5;  // Gym's "length": half the pole
  double force_mag = 10.0;   // N per unit action
  double tau = 0.02;         // s per step
  double friction = 0.0;     // viscous cart friction b (N per m/s), eq. 9
  double theta_limit = 12.0 * 2.0 * std::numbers::pi / 360.0;
  double x_limit = 2.4;
  int max_steps = 2000;        // time limit (truncation, not a terminal state)
  double reset_range = 0.05;  // reset: each state uniform in [-r, r)
};

struct CartPoleState {
  double x = 0, x_dot = 0, theta = 0, theta_dot = 0;
};

// The state as (x, x_dot, theta, theta_dot), the order of the runtime's
// profile (core/plants/cartpole/profile.hpp): the host's one conversion.
inline std::array<double, 4> as_array(const CartPoleState& s) { return {s.x, s.x_dot, s.theta, s.theta_dot}; }

// StepResult (sim/plant_sim.hpp): reward +1 for every step taken, including
// the terminating one (Gym); terminated when |theta| or |x| left its limit.

// One explicit-Euler step of the dynamics, without episode bookkeeping.
// Friction enters Gym's model as an extra cart force -b*x_dot (eq. 9).
inline CartPoleState cartpole_dynamics(const CartPoleParams& p, const CartPoleState& s,
                                       double force) {
  const double total_mass = p.mass_cart + p.mass_pole;
  const double polemass_length = p.mass_pole * p.half_length;
  const double cos_t = det::cos(s.theta);
  const double sin_t = det::sin(s.theta);
  const double temp =
      (force - p.friction * s.x_dot + polemass_length * s.theta_dot * s.theta_dot * sin_t) /
      total_mass;
  const double theta_acc =
      (p.gravity * sin_t - cos_t * temp) /
      (p.half_length * (4.0 / 3.0 - p.mass_pole * cos_t * cos_t / total_mass));
  const double x_acc = temp - polemass_length * theta_acc * cos_t / total_mass;
  CartPoleState n;
  n.x = s.x + p.tau * s.x_dot;
  n.x_dot = s.x_dot + p.tau * x_acc;
  n.theta = s.theta + p.tau * s.theta_dot;
  n.theta_dot = s.theta_dot + p.tau * theta_acc;
  return n;
}

inline bool cartpole_out_of_bounds(const CartPoleParams& p, const CartPoleState& s) {
  return s.x < -p.x_limit || s.x > p.x_limit || s.theta < -p.theta_limit ||
         s.theta > p.theta_limit;
}

struct CartPoleMonitor;

class CartPole {
 public:
  using Params = CartPoleParams;
  using State = CartPoleState;
  using Monitor = CartPoleMonitor;  // what a campaign reports of an episode (below)
  static constexpr int kObservationDim = 4;
  static std::array<double, 4> observe(const CartPoleState& s) { return as_array(s); }

  explicit CartPole(const CartPoleParams& params = {}) : params_(params) {}

  const CartPoleState& reset(std::mt19937_64& rng) {
    std::uniform_real_distribution<double> u(-params_.reset_range, params_.reset_range);
    // Fixed evaluation order (x, x_dot, theta, theta_dot) for determinism.
    CartPoleState s;
    s.x = u(rng);
    s.x_dot = u(rng);
    s.theta = u(rng);
    s.theta_dot = u(rng);
    return reset(s);
  }

  const CartPoleState& reset(const CartPoleState& s) {
    state_ = s;
    steps_ = 0;
    done_ = false;
    return state_;
  }

  StepResult step(double action) {
    state_ = cartpole_dynamics(params_, state_, params_.force_mag * clamp_action(action));
    ++steps_;
    const bool terminated = cartpole_out_of_bounds(params_, state_);
    const bool truncated = !terminated && steps_ >= params_.max_steps;
    done_ = terminated || truncated;
    return {1.0, terminated, truncated};
  }

  const CartPoleState& state() const { return state_; }
  const CartPoleParams& params() const { return params_; }
  int steps() const { return steps_; }  // steps since the last reset
  bool done() const { return done_; }

 private:
  CartPoleParams params_;
  CartPoleState state_{};
  int steps_ = 0;
  bool done_ = false;
};

// An episode survives when it runs all its steps inside the limits (it
// ends at the first step that leaves them: Gym's termination); reported are
// the worst |θ| and |x| of the true state after each step
// (sim/episode_monitor.hpp).
struct CartPoleMonitor {
  static constexpr std::array<ReportedValue, 2> kReported{{{"abs_theta", "|θ|", "rad", 3}, {"abs_x", "|x|", "m", 2}}};
  static constexpr std::array<PlotChannel, 2> kPlotChannels{{{2, "rad"}, {0, "m"}}};  // θ, x
  static constexpr const char* kSurvival = "|θ| ≤ 0.2095 rad and |x| ≤ 2.4 m";

  explicit CartPoleMonitor(const CartPoleParams&) {}
  bool failed(const StepResult& r, const CartPoleState& s) {
    worst_[0] = std::max(worst_[0], std::fabs(s.theta));
    worst_[1] = std::max(worst_[1], std::fabs(s.x));
    failed_ = failed_ || r.terminated;
    return r.terminated;
  }
  bool survived() const { return !failed_; }
  const std::array<double, 2>& worst() const { return worst_; }

 private:
  std::array<double, 2> worst_{0.0, 0.0};
  bool failed_ = false;
};

static_assert(SimulatedPlant<CartPole>);
static_assert(MonitoredSimulation<CartPole>);

// The cart-pole as a training task (the contract: PlantTask, sim/plant_sim.hpp).
struct CartPoleTask {
  using Sim = CartPole;
  using Obs = std::array<double, 4>;
  static constexpr bool kHasFriction = true;
  static constexpr bool kShapes = true;
  static CartPoleParams make_params(int max_steps, double friction) {
    CartPoleParams p;
    p.max_steps = max_steps;
    p.friction = friction;
    return p;
  }
  static CartPoleState state_of(const Obs& o) { return {o[0], o[1], o[2], o[3]}; }
  // The paper's +1 per step, minus the optional shaping (exactly 1 without).
  static double score(const CartPoleParams& p, const Obs&, double, const Obs& s2, const RewardShaping& w) {
    if (w.theta_weight == 0 && w.x_weight == 0) return 1.0;  // also for a huge predicted state
    const double th = s2[2] / p.theta_limit, x = s2[0] / p.x_limit;
    return 1.0 - w.theta_weight * th * th - w.x_weight * x * x;
  }
  static bool failed(const CartPoleParams& p, const Obs& s2) { return cartpole_out_of_bounds(p, state_of(s2)); }
  static double failure_score(const CartPoleParams& p, const RewardShaping& w) {
    return score(p, {}, 0, {p.x_limit, 0, p.theta_limit, 0}, w);
  }
  // Episode length: what avg40, PT and the gate's arming compare.
  static double episode_measure(int steps, double) { return steps; }
  // Survival: the episode reached the time limit without leaving Gym's limits.
  struct Survival {
    void on_state(const CartPoleParams&, const CartPoleState&) {}
    bool survived(const CartPoleParams& p, int steps) const { return steps >= p.max_steps; }
  };
  // LQR coordinates: the state itself (the operating point is 0).
  static constexpr int kLqrDim = 4;
  static std::array<double, 4> lqr_step(const CartPoleParams& p, const std::array<double, 4>& x, double action) {
    return as_array(cartpole_dynamics(p, state_of(x), p.force_mag * action));
  }
  static Obs fallback_weights(const std::array<double, 4>& k) { return {-k[0], -k[1], -k[2], -k[3]}; }
  static double action_scale(const CartPoleParams& p) { return p.force_mag; }  // per unit action, N
  static double angle(const CartPoleState& s) { return s.theta; }
  static constexpr bool kHasPosition = true;
  static double position(const CartPoleState& s) { return s.x; }
  // The trainer's defaults for this plant (docs/trainer.md gives the reasons).
  static constexpr std::array<float, 4> kDefaultObsScale{2.4f, 3.0f, 0.2095f, 3.5f};
  static constexpr std::array<float, 4> kDefaultDeltaScale{20.0f, 5.0f, 20.0f, 3.0f};
  static constexpr std::array<double, 4> kDefaultLqrQ{1.0, 1.0, 10.0, 1.0};
  static constexpr double kDefaultLqrR = 1.0;
  static constexpr double kDefaultArmScore = 1000;     // steps
  static constexpr double kDefaultPtThreshold = 1100;  // avg40 steps
  // `imb report` (sim/plant_sim.hpp, ReportMark): the paper's Fig. 8 levels and 1900 ≈ solved.
  struct Report {
    static constexpr const char* kName = "Cart-pole";
    static constexpr const char* kMeasure = "steps";
    static constexpr std::array<int, 4> kLevels{500, 1000, 1500, 1900};
    static constexpr const char* kSurvived = "balanced";
    static constexpr const char* kReference =
        "Paper's reference (IMB-DDPG paper, cart-pole, Fig. 8): IMB-DDPG reaches a last-40 average of 1500 at ~310 "
        "real episodes; plain DDPG stays below 1000 after 500 episodes.";
    static constexpr std::array<ReportMark, 2> kMarks{{{310, 1500, "paper: IMB-DDPG 1500 at ~310", true},
                                                       {500, 1000, "paper: DDPG < 1000 at 500", false}}};
    static constexpr double kPlotMin = 0, kPlotMax = 2100;
  };
  // `imb blob example` (tools/blob/example_blob.hpp): the termination box and
  // typical velocity magnitudes as normalisation ranges, hand-picked LQR-like
  // fallback gains (action per state unit) and a typical |Δs| over one 20 ms
  // step as the VE's output scale.
  static constexpr std::array<float, 4> kExampleStateRange{2.4f, 3.0f, 0.2095f, 3.0f};
  static constexpr std::array<float, 4> kExampleFallbackGains{1.0f, 1.5f, 18.0f, 3.0f};
  static constexpr std::array<float, 4> kExampleVeOutputScale{0.06f, 0.2f, 0.06f, 0.3f};
};
static_assert(PlantTask<CartPoleTask>);

// The firmware's closed loop on the chip (targets/mps2/fw_control_loop.cpp,
// through the generated firmware_simulation.hpp): the simulation and the
// state its one episode starts from, near upright.
namespace firmware_demo::cartpole {
using Simulation = CartPole;
inline constexpr CartPoleState kStart{0.05, 0.0, 0.03, 0.0};
}  // namespace firmware_demo::cartpole

}  // namespace imb::plant
