#pragma once
// The IMB-DDPG training loop: real and simulated episodes, the VE, SR, SEB
// and PT as the variant enables them. One Trainer is one run; it is fully
// determined by its TrainConfig (seed included) on a given build.
//
// Episode order: after every episode (real or simulated) the next one is
// simulated with probability SR(N_real) (or always, while PT holds the agent
// in the VE). All gradient updates of an episode run when it ends:
// min(round(updates_per_step * steps), max_updates_per_episode) DDPG updates,
// and after a real episode first ve.train_steps VE steps. Variants with
// per_real_step budget instead make round(u * real steps) updates after a real
// episode and none after a simulated one.
//
// The actor that acts on the plant: the learner itself, or, once the gate is
// armed (an actor reached gate.arm_score on the plant), the deployed actor,
// which only a VE-validated learner replaces.
// best() is always an actor that acted on the plant, never a snapshot taken
// after untested updates.
// The VE is an ensemble (ve_ensemble.hpp): one member for every variant but
// imb-ens, where the gate must pass in every member, simulated steps are cut
// where members disagree, and a hashed share of real steps is held out.
#include <chrono>
#include <cstdint>
#include <deque>
#include <functional>
#include <limits>
#include <memory>
#include <optional>
#include <random>
#include <vector>

#include "tools/train/ddpg.hpp"
#include "tools/train/noise.hpp"
#include "tools/train/replay_buffer.hpp"
#include "tools/train/schedule.hpp"
#include "tools/train/train_config.hpp"
#include "tools/train/train_plant.hpp"
#include "tools/train/ve_ensemble.hpp"
#include "tools/train/virtual_env.hpp"
#include "tools/train/worker_pool.hpp"

namespace imb::train {

struct EpisodeRecord {
  int episode = 0;  // 1-based over all episodes
  bool real = true;
  int real_index = 0;  // real episodes so far, this one included
  int steps = 0;
  double reward = 0;
  // Real episodes: the sum of the plant's step score, what the gate compares
  // (sim/<plant>.hpp: e.g. the steps survived, or the plant's own return).
  double score = 0;
  double avg40_real = 0;  // mean episode measure (the plant's: length, return) of the last 40 real ones
  double sr = 0;
  PtMode pt_mode = PtMode::off;
  double ve_loss = std::numeric_limits<double>::quiet_NaN();
  std::int64_t real_steps_total = 0;
  double wall_s = 0;
  bool reached_horizon = false;  // sim: ran sim.horizon steps without a predicted failure
  bool survived = false;         // real: the plant's survival rule held (sim/<plant>.hpp)
  // Gate and rollouts (gate.csv), real episodes only.
  int deployed_generation = 0;        // which deployed actor played this episode
  double gate_learner = std::numeric_limits<double>::quiet_NaN();   // VE score of the learner
  double gate_deployed = std::numeric_limits<double>::quiet_NaN();  // ... of the deployed actor
  bool deployed_learner = false;      // the learner passed and is now deployed
  bool restored_best = false;         // a collapse restored the best validated actor
  double ve_heldout = std::numeric_limits<double>::quiet_NaN();  // VE loss on this episode before training on it
  double model_share = 0;             // share of model data in the next batches
  int updates = 0;                    // gradient updates after this episode
  // Held-out split (ensemble variants): each member's loss (7) on the
  // validation transitions after this episode's VE training, and their mean.
  double ve_val_error = std::numeric_limits<double>::quiet_NaN();
  std::vector<double> ve_val_members;
};

struct Snapshot {
  std::vector<float> actor;
  std::vector<float> ve;
};

class Trainer {
 public:
  explicit Trainer(const ResolvedConfig& cfg);

  // Runs until cfg.episodes real episodes (or the time guard); calls
  // on_episode after every episode.
  void run(const std::function<void(const EpisodeRecord&)>& on_episode);
  // Plays one episode (exposed for tests). kind: real or simulated.
  EpisodeRecord play_episode(bool real);

  const TrainConfig& config() const { return cfg_; }
  const Variant& variant() const { return variant_; }
  const Ddpg& agent() const { return agent_; }
  Ddpg& agent() { return agent_; }
  // The VE (ensemble member 0: the one exported); nullptr without a VE.
  const VirtualEnv* ve() const { return ve_ ? &ve_->member(0) : nullptr; }
  const VeEnsemble* ve_ensemble() const { return ve_.get(); }
  // Real transitions held out of VE training (the last kValidationKept), or nullptr.
  const ReplayBuffer* ve_validation() const { return validation_.get(); }
  // Is the real step with this 0-based index held out? (a hash of the index: no rng)
  bool held_out(std::int64_t real_step) const;
  // The ensemble's disagreement bound on the held-out split; empty without one.
  std::optional<VeCalibration> ve_calibration();
  std::int64_t disagreement_cuts() const { return disagreement_cuts_; }
  const ReplayBuffer& real_buffer() const { return real_buf_; }
  const ReplayBuffer* seb() const { return seb_.get(); }
  const ObsNormaliser& normaliser() const { return norm_; }
  const PerformanceThreshold& pt() const { return pt_; }
  const Snapshot& best() const { return best_; }
  double best_score() const { return best_score_; }
  double best_avg40() const { return best_avg40_; }
  int deployments() const { return generation_; }
  bool gate_armed() const { return gate_armed_; }
  int restores() const { return restores_; }
  // The plant survived budget.hold_episodes real episodes in a row.
  bool holding() const { return held_streak_ >= cfg_.budget.hold_episodes; }
  const ReplayBuffer* model_pool() const { return pool_.get(); }
  double avg40() const;
  int real_episodes() const { return real_episodes_; }
  int sim_episodes() const { return sim_episodes_; }
  std::int64_t real_steps() const { return real_steps_; }
  std::int64_t sim_steps() const { return sim_steps_; }
  std::int64_t updates() const { return updates_; }
  // Simulated transitions that went into actor/critic batches (SEB mixing).
  std::int64_t agent_simulated_samples() const { return agent_simulated_samples_; }
  bool stopped_by_time() const { return stopped_by_time_; }
  Snapshot snapshot() const;
  // Deterministic action of the current actor for a physical observation.
  double policy(const Obs& s) const;
  const TrainPlant& plant() const { return *plant_; }

 private:
  void normalise(const Obs& s, float* out) const;
  EpisodeRecord play_real_episode();
  EpisodeRecord play_sim_episode();
  double reward_of(const Obs& s, double a, const Obs& s2) const;
  double step_score(const Obs& s, double a, const Obs& s2) const;
  int update_budget(int steps, bool real) const;
  void train_agent(int updates);
  void branch_rollouts(int real_steps);
  double ve_score(const Mlp& actor, std::uint64_t seed, int member) const;
  void validate_ve(EpisodeRecord& rec);
  void gate_after_updates(EpisodeRecord& rec);
  void score_acting_actor(EpisodeRecord& rec);
  double train_ve();
  Obs sim_start_state();
  bool next_is_simulated();

  TrainConfig cfg_;
  Variant variant_;
  std::unique_ptr<TrainPlant> plant_;
  int dim_;
  ObsNormaliser norm_;
  std::mt19937_64 init_rng_, env_rng_, noise_rng_, sample_rng_, kind_rng_, sim_rng_;
  Ddpg agent_;
  std::unique_ptr<VeEnsemble> ve_;
  std::unique_ptr<ReplayBuffer> validation_;  // copies of the held-out real transitions
  double validation_share_ = 0;
  std::mt19937_64 member_rng_;                // TS1: the member of each simulated step
  std::int64_t disagreement_cuts_ = 0;
  ReplayBuffer real_buf_;
  std::unique_ptr<ReplayBuffer> seb_;
  ExplorationNoise noise_;
  PerformanceThreshold pt_;
  Batch batch_;
  std::deque<double> last40_;  // episode measures
  int episodes_ = 0, real_episodes_ = 0, sim_episodes_ = 0;
  std::int64_t real_steps_ = 0, sim_steps_ = 0, updates_ = 0, agent_simulated_samples_ = 0;
  double last_ve_loss_ = std::numeric_limits<double>::quiet_NaN();
  double best_avg40_ = -std::numeric_limits<double>::infinity();
  Snapshot best_;
  bool stopped_by_time_ = false;
  std::unique_ptr<ReplayBuffer> pool_;  // rollout model pool
  std::mt19937_64 rollout_rng_, gate_rng_;
  Mlp acting_;                 // the actor that plays real episodes under the gate
  Ddpg::Weights deployed_weights_, best_weights_;
  double deployed_ve_score_ = 0;
  int generation_ = 0, best_generation_ = -1, restores_ = 0, held_streak_ = 0;
  bool gate_armed_ = false;
  double gen_real_sum_ = 0;
  int gen_real_count_ = 0;
  double model_share_ = 0;
  double ve_error_level_ = 0;  // error_level of the newest held-out VE error (schedule.hpp)
  double best_score_ = -std::numeric_limits<double>::infinity();
  std::chrono::steady_clock::time_point start_;
  std::unique_ptr<WorkerPool> workers_;  // run.threads; the results do not depend on its size
};

}  // namespace imb::train
