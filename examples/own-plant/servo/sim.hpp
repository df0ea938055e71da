#pragma once
// The simulation half of the example's own plant (profile.hpp is the
// runtime half): a mass–spring–damper position servo. A carriage of mass m on
// a spring k and a damper c, pushed by a motor (force 5 N · action) and pulled
// by a constant load (−1.5 N: with the motor off it sags 0.375 m off the set
// point), between end stops at ±1 m. Semi-implicit Euler at 50 Hz, in double:
//
//   a   = (F_motor + F_load − k x − c v) / m
//   v'  = v + a dt,   x' = x + v' dt;   terminated when |x'| > 1 m (an end stop)
//
// The three contracts of the installed package (sim/plant_sim.hpp,
// sim/episode_monitor.hpp): ServoSim (SimulatedPlant), ServoMonitor (what the
// fault campaign reports and when an episode survived) and ServoTask
// (PlantTask: what the trainer needs: reward, termination, survival, the
// linearisation for the LQR fallback, the trainer's defaults).
#include <algorithm>
#include <array>
#include <cmath>
#include <random>

#include "sim/episode_monitor.hpp"
#include "sim/plant_sim.hpp"

namespace servo {

namespace plant = imb::plant;

struct Params {
  double m = 1.0;          // kg
  double k = 4.0;          // N/m
  double c = 0.4;          // N·s/m (damping ratio 0.1: it rings for seconds)
  double f_max = 5.0;      // N, the motor's peak force (action 1)
  double f_load = -1.5;    // N, constant
  double dt = 0.02;        // s
  double x_limit = 1.0;    // m, the end stops
  double reset_x = 0.5;    // reset: x uniform in [−r, r)
  double reset_v = 0.5;    // reset: v uniform in [−r, r)
  int max_steps = 250;     // 5 s
};

struct State {
  double x = 0, v = 0;  // m from the set point, m/s
};

// Survival, the one definition (the trainer's and the campaign's): no end
// stop, and from kSettleSteps (2 s) on within kBandM of the set point.
inline constexpr int kSettleSteps = 100;
inline constexpr double kBandM = 0.15;

inline State servo_step(const Params& p, const State& s, double force, bool with_load = true) {
  const double acc = (force + (with_load ? p.f_load : 0.0) - p.k * s.x - p.c * s.v) / p.m;
  const double v = s.v + acc * p.dt;
  return {s.x + v * p.dt, v};
}

// Reward of a step that ends in `s` (0 when it hit an end stop): 1 at the set
// point at rest, 0 beyond 0.25 m.
inline double servo_reward(const Params& p, const State& s) {
  if (std::fabs(s.x) > p.x_limit) return 0.0;
  return 1.0 - std::min(1.0, 16.0 * s.x * s.x + 0.1 * s.v * s.v);
}

struct ServoMonitor;

class ServoSim {
 public:
  using Params = servo::Params;
  using State = servo::State;
  using Monitor = ServoMonitor;
  static constexpr int kObservationDim = 2;
  static std::array<double, 2> observe(const State& s) { return {s.x, s.v}; }

  explicit ServoSim(const Params& params = {}) : params_(params) {}

  const State& reset(std::mt19937_64& rng) {
    std::uniform_real_distribution<double> x(-params_.reset_x, params_.reset_x);
    std::uniform_real_distribution<double> v(-params_.reset_v, params_.reset_v);
    State s;
    s.x = x(rng);  // fixed draw order: x, then v
    s.v = v(rng);
    return reset(s);
  }
  const State& reset(const State& s) {
    state_ = s;
    steps_ = 0;
    done_ = false;
    return state_;
  }
  plant::StepResult step(double action) {
    state_ = servo_step(params_, state_, params_.f_max * plant::clamp_action(action));
    ++steps_;
    const bool terminated = std::fabs(state_.x) > params_.x_limit;
    const bool truncated = !terminated && steps_ >= params_.max_steps;
    done_ = terminated || truncated;
    return {servo_reward(params_, state_), terminated, truncated};
  }
  const State& state() const { return state_; }
  const Params& params() const { return params_; }
  int steps() const { return steps_; }
  bool done() const { return done_; }

 private:
  Params params_;
  State state_{};
  int steps_ = 0;
  bool done_ = false;
};

struct ServoMonitor {
  static constexpr std::array<plant::ReportedValue, 1> kReported{
      {{"abs_position_settled", "|x| once settled", "m", 3}}};
  static constexpr std::array<plant::PlotChannel, 2> kPlotChannels{{{0, "m"}, {1, "m/s"}}};
  static constexpr const char* kSurvival = "no end stop, and within 0.15 m of the set point from 2 s on";

  explicit ServoMonitor(const Params&) {}
  bool failed(const plant::StepResult& r, const State& s) {
    ++steps_;
    if (steps_ >= kSettleSteps) worst_[0] = std::max(worst_[0], std::fabs(s.x));
    failed_ = failed_ || r.terminated || (steps_ >= kSettleSteps && std::fabs(s.x) > kBandM);
    return failed_;
  }
  bool survived() const { return !failed_; }
  const std::array<double, 1>& worst() const { return worst_; }

 private:
  std::array<double, 1> worst_{0.0};
  int steps_ = 0;
  bool failed_ = false;
};

static_assert(plant::SimulatedPlant<ServoSim>);
static_assert(plant::MonitoredSimulation<ServoSim>);

struct ServoTask {
  using Sim = ServoSim;
  using Obs = std::array<double, 2>;
  static constexpr bool kHasFriction = false;
  static constexpr bool kShapes = false;
  static Params make_params(int max_steps, double) {
    Params p;
    p.max_steps = max_steps;
    return p;
  }
  static double score(const Params& p, const Obs&, double, const Obs& s2, const plant::RewardShaping&) {
    return servo_reward(p, {s2[0], s2[1]});
  }
  static bool failed(const Params& p, const Obs& s2) { return std::fabs(s2[0]) > p.x_limit; }
  static double failure_score(const Params&, const plant::RewardShaping&) { return 0.0; }
  static double episode_measure(int, double score) { return score; }  // the return

  struct Survival {
    int step = 0;
    bool failed = false;
    void on_state(const Params& p, const State& s) {
      failed = failed || std::fabs(s.x) > p.x_limit || (step >= kSettleSteps && std::fabs(s.x) > kBandM);
      ++step;
    }
    bool survived(const Params& p, int steps) const { return !failed && steps >= p.max_steps; }
  };

  // The LQR's model: the servo without its load (a constant disturbance the
  // fallback's integral-free feedback leaves a small offset for).
  static constexpr int kLqrDim = 2;
  static std::array<double, 2> lqr_step(const Params& p, const std::array<double, 2>& x, double action) {
    const State n = servo_step(p, {x[0], x[1]}, p.f_max * action, false);
    return {n.x, n.v};
  }
  static Obs fallback_weights(const std::array<double, 2>& k) { return {-k[0], -k[1]}; }
  static double action_scale(const Params& p) { return p.f_max; }
  static double angle(const State&) { return 0.0; }
  static constexpr bool kHasPosition = true;
  static double position(const State& s) { return s.x; }
  static constexpr std::array<float, 2> kDefaultObsScale{0.5f, 1.0f};
  static constexpr std::array<float, 2> kDefaultDeltaScale{50.0f, 5.0f};
  static constexpr std::array<double, 2> kDefaultLqrQ{50.0, 1.0};
  static constexpr double kDefaultLqrR = 1.0;
  static constexpr double kDefaultArmScore = 200;     // return of one episode (250 at most)
  static constexpr double kDefaultPtThreshold = 180;  // avg40 return
};
static_assert(plant::PlantTask<ServoTask>);

}  // namespace servo
