#pragma once
// An ensemble of virtual environments (PETS: Chua et al. 2018; MBPO: Janner
// et al. 2019). K members, each with its own initialisation and its own
// stream of batches (independent draws with replacement: a bootstrap), all
// trained on the same buffer's training transitions (never its held-out
// validation ones). Simulated steps use one member drawn per step ("TS1");
// the members' disagreement on a step (max over state dimensions of the
// standard deviation of their predicted changes, normalised delta units)
// tells how far the step is from what the data support.
// K = 1 is the single VE of the paper, bit for bit: member 0 is initialised
// and fed from the trainer's own streams, and nothing else draws.
#include <array>
#include <cmath>
#include <cstdint>
#include <memory>
#include <random>
#include <vector>

#include "tools/train/virtual_env.hpp"

namespace imb::train {

// The disagreement bound calibrated on held-out real transitions: a
// one-step error of at most factor[k] x disagreement on dimension k held for
// `quantile` of them (factor_all: on every dimension at once), and the
// one-step errors' 99th and 99.9th percentiles per dimension, physical units.
struct VeCalibration {
  int members = 0;
  int transitions = 0;
  double quantile = 0.99;
  std::vector<double> factor, error_p99, error_p999;  // one per observation channel
  double factor_all = 0;  // inf where some error came with zero disagreement (K = 1)
};

// The calibration from per-transition errors |mean prediction - truth| and
// disagreements, both in normalised delta units (the factor is a ratio; the
// percentiles are converted to physical units with delta_scale).
// One row of `error` and `disagreement` per transition, delta_scale.size() entries each.
VeCalibration calibrate_disagreement(const std::vector<std::vector<double>>& error,
                                     const std::vector<std::vector<double>>& disagreement,
                                     const std::vector<float>& delta_scale, int members);

// Is the real step with this 0-based index in the held-out split of this
// share? splitmix64 of the index below share x 2^64: a hash, no rng, so no other stream shifts.
bool held_out_step(std::int64_t real_step, double share);

// The smallest value v with at least q of `values` <= v (values are reordered).
double quantile_at_least(std::vector<double>& values, double q);

class VeEnsemble {
 public:
  // Member 0 from init_rng (the trainer's init stream, as the single VE);
  // member m >= 1 from member_init[m - 1]; member_batch[m - 1] feeds its batches.
  VeEnsemble(const VeParams& p, const ObsNormaliser& norm, std::mt19937_64& init_rng,
             std::vector<std::mt19937_64> member_init, std::vector<std::mt19937_64> member_batch);

  int size() const { return static_cast<int>(members_.size()); }
  // Trains every member on the pool's threads (nullptr: the calling one), same bits.
  void set_pool(WorkerPool* pool);
  const VirtualEnv& member(int m) const { return *members_[static_cast<std::size_t>(m)]; }
  VirtualEnv& member(int m) { return *members_[static_cast<std::size_t>(m)]; }

  // `steps` Adam steps of every member on batches of `batch` training
  // transitions of buf; member 0 draws from rng0 (the trainer's sampling
  // stream). Returns the members' mean last loss.
  double train(const ReplayBuffer& buf, const ObsNormaliser& norm, std::mt19937_64& rng0, int batch,
               int steps);

  struct Step {
    Obs next;
    double disagreement = 0;  // 0 with one member
  };
  // One simulated step: every member predicts, a member drawn from rng
  // (no draw with one member) gives the next state.
  Step step(const Obs& s, double action, std::mt19937_64& rng) const;
  int dim() const { return members_.front()->dim(); }

  // Each member's loss (7) on a held-out batch, normalised delta units.
  std::vector<double> validation_errors(const Batch& b);
  // The disagreement bound on a held-out batch (see VeCalibration).
  VeCalibration calibrate(const Batch& b);

  std::int64_t trained_samples() const;
  std::int64_t trained_simulated_samples() const;

 private:
  std::vector<std::unique_ptr<VirtualEnv>> members_;
  std::vector<std::mt19937_64> batch_rng_;  // members 1..K-1
  Batch batch_;
  WorkerPool* pool_ = nullptr;
};

inline bool finite_state(const Obs& s, int dim) {
  for (int k = 0; k < dim; ++k)
    if (!std::isfinite(s[static_cast<std::size_t>(k)])) return false;
  return true;
}

// How a simulated rollout ended.
struct RolloutEnd {
  int steps = 0;       // transitions stored
  bool cut = false;    // stopped before a step whose disagreement exceeded the bound
  bool failed = false; // the last stored step left the plant's limits (terminal)
};

// Plays up to max_steps simulated steps from s: action = policy(s), the next
// state from one member (TS1). Stops before a step whose disagreement exceeds
// max_disagreement (a truncation, nothing stored) or whose prediction is not
// finite; after a stored step the plant's task calls failed (terminal). store(s, a, s2, failed)
// receives every step kept. Simulated episodes and branched rollouts both run here.
template <class Policy, class Store>
RolloutEnd roll_out(const VeEnsemble& ve, const TrainPlant& rules, Obs s,
                    int max_steps, double max_disagreement, std::mt19937_64& member_rng, Policy&& policy,
                    Store&& store) {
  RolloutEnd end;
  for (int k = 0; k < max_steps; ++k) {
    const double a = policy(s);
    const VeEnsemble::Step step = ve.step(s, a, member_rng);
    if (step.disagreement > max_disagreement) {
      end.cut = true;
      break;
    }
    if (!finite_state(step.next, ve.dim())) break;
    end.failed = rules.failed(step.next);
    store(s, a, step.next, end.failed);
    ++end.steps;
    if (end.failed) break;
    s = step.next;
  }
  return end;
}

}  // namespace imb::train
