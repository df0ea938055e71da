#pragma once
// The two episode-level controllers of IMB-DDPG:
//  - SimulationRate (paper 3-2): the probability that the next episode is
//    simulated; constant, or eq. (8):
//      SR(N) = psi (tanh(eta (N - EPmin)) - tanh(eta (N - EPmax))) / 2
//    with N the number of REAL episodes completed so far.
//  - PerformanceThreshold (paper 3-4), a three-state machine:
//      off --(avg40 > threshold)--> armed --(avg40 < threshold)--> ve_training
//      ve_training --(exit_consecutive consecutive simulated episodes reach
//                     the simulated horizon, or max_sim_episodes spent)--> off
//    avg40 is checked after every real episode. After the return the switch
//    re-arms only once avg40 exceeds the threshold again (edge-triggered), so
//    an average still depressed by the collapse does not bounce the agent
//    straight back into the VE.
#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "sim/det_math.hpp"
#include "tools/train/run_folder_format.hpp"

namespace imb::train {

enum class SrKind { none, constant, variable };

struct SrParams {
  SrKind kind = SrKind::variable;
  double constant = 0.2;
  double psi = 0.6, eta = 0.1, ep_min = 50, ep_max = 150;
  // Eq. (8)'s rise gated on the VE's error instead of the episode count:
  // SR = psi · error_level · (1 − tanh(eta (N − ep_max))) / 2 (docs/trainer.md).
  // Set from the variant (or sr.error_gated) when the config is resolved.
  bool error_gated = false;
};

// 1 at `good` or below, 0 at `bad` or above, log-linear between: how far a
// model error (loss 7) has fallen from unusable to good. NaN (no error yet) is 0.
inline double error_level(double error, double good, double bad) {
  if (!(error == error)) return 0.0;
  const double lg = det::log(good), lb = det::log(bad);  // det::: the same bits on every CPU
  return std::clamp((lb - det::log(std::max(error, 1e-30))) / (lb - lg), 0.0, 1.0);
}

// `ve_error_level`: error_level of the VE's newest held-out error; used only
// with error_gated.
inline double simulation_rate(const SrParams& p, int real_episodes_done, double ve_error_level = 0.0) {
  const double n = real_episodes_done;
  switch (p.kind) {
    case SrKind::none: return 0.0;
    case SrKind::constant: return p.constant;
    case SrKind::variable:
      if (p.error_gated) return p.psi * ve_error_level * (1.0 - det::tanh(p.eta * (n - p.ep_max))) / 2.0;
      return p.psi * (det::tanh(p.eta * (n - p.ep_min)) - det::tanh(p.eta * (n - p.ep_max))) / 2.0;
  }
  return 0.0;
}

struct PtParams {
  bool enabled = false;
  double threshold = 1100;
  int exit_consecutive = 3;    // simulated episodes in a row that reach the horizon
  int max_sim_episodes = 100;  // guard: return to the plant after this many anyway
};

class PerformanceThreshold {
 public:
  explicit PerformanceThreshold(PtParams p) : p_(p) {}

  PtMode mode() const { return mode_; }
  int entries() const { return entries_; }

  // After each real episode, with the current last-40 real average.
  void on_real_episode(double avg40) {
    if (!p_.enabled) return;
    if (mode_ == PtMode::off && avg40 > p_.threshold) {
      mode_ = PtMode::armed;
    } else if (mode_ == PtMode::armed && avg40 < p_.threshold) {
      mode_ = PtMode::ve_training;
      streak_ = 0;
      spent_ = 0;
      ++entries_;
    }
  }

  // After each simulated episode while in ve_training: did it run the whole
  // simulated horizon without a predicted failure?
  void on_sim_episode(bool reached_horizon) {
    if (mode_ != PtMode::ve_training) return;
    ++spent_;
    streak_ = reached_horizon ? streak_ + 1 : 0;
    if (streak_ >= p_.exit_consecutive || spent_ >= p_.max_sim_episodes) mode_ = PtMode::off;
  }

 private:
  PtParams p_;
  PtMode mode_ = PtMode::off;
  int streak_ = 0, spent_ = 0, entries_ = 0;
};

}  // namespace imb::train
