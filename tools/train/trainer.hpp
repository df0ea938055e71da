#pragma once
// The IMB-DDPG training loop: real and simulated episodes, the VE, SR, SEB
// and PT as the variant enables them. One Trainer is one run; it is fully
// determined by its TrainConfig (seed included) on a given build.
//
// Episode order: after every episode (real or simulated) the next one is
// simulated with probability SR(N_real) (or always, while PT holds the agent
// in the VE). All gradient updates of an episode run when it ends:
// min(round(updates_per_step * steps), max_updates_per_episode) DDPG updates,
// and after a real episode first ve.train_steps VE steps.
#include <chrono>
#include <cstdint>
#include <deque>
#include <functional>
#include <memory>
#include <optional>
#include <random>
#include <vector>

#include "tools/plant/cartpole.hpp"
#include "tools/train/ddpg.hpp"
#include "tools/train/noise.hpp"
#include "tools/train/replay_buffer.hpp"
#include "tools/train/schedule.hpp"
#include "tools/train/train_config.hpp"
#include "tools/train/virtual_env.hpp"

namespace imb::train {

struct EpisodeRecord {
  int episode = 0;  // 1-based over all episodes
  bool real = true;
  int real_index = 0;  // real episodes so far, this one included
  int steps = 0;
  double reward = 0;
  double avg40_real = 0;
  double sr = 0;
  PtMode pt_mode = PtMode::off;
  double ve_loss = std::numeric_limits<double>::quiet_NaN();
  std::int64_t real_steps_total = 0;
  double wall_s = 0;
  bool reached_horizon = false;  // sim: ran sim.horizon steps without a predicted failure
};

struct Snapshot {
  std::vector<float> actor;
  std::vector<float> ve;
};

class Trainer {
 public:
  explicit Trainer(const TrainConfig& cfg);

  // Runs until cfg.episodes real episodes (or the time guard); calls
  // on_episode after every episode.
  void run(const std::function<void(const EpisodeRecord&)>& on_episode);
  // Plays one episode (exposed for tests). kind: real or simulated.
  EpisodeRecord play_episode(bool real);

  const TrainConfig& config() const { return cfg_; }
  const Variant& variant() const { return variant_; }
  const Ddpg& agent() const { return agent_; }
  Ddpg& agent() { return agent_; }
  const VirtualEnv* ve() const { return ve_.get(); }
  const ReplayBuffer& real_buffer() const { return real_buf_; }
  const ReplayBuffer* seb() const { return seb_.get(); }
  const ObsNormaliser& normaliser() const { return norm_; }
  const PerformanceThreshold& pt() const { return pt_; }
  const Snapshot& best() const { return best_; }
  double best_avg40() const { return best_avg40_; }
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
  // Deterministic action of the current actor for a physical state.
  double policy(const plant::CartPoleState& s) const;

 private:
  void normalise(const plant::CartPoleState& s, float* out) const;
  void train_agent(int steps);
  double train_ve();
  plant::CartPoleState sim_start_state();
  bool next_is_simulated();

  TrainConfig cfg_;
  Variant variant_;
  ObsNormaliser norm_;
  std::mt19937_64 init_rng_, env_rng_, noise_rng_, sample_rng_, kind_rng_, sim_rng_;
  plant::CartPole plant_;
  Ddpg agent_;
  std::unique_ptr<VirtualEnv> ve_;
  ReplayBuffer real_buf_;
  std::unique_ptr<ReplayBuffer> seb_;
  ExplorationNoise noise_;
  PerformanceThreshold pt_;
  Batch batch_, ve_batch_;
  std::deque<int> last40_;
  int episodes_ = 0, real_episodes_ = 0, sim_episodes_ = 0;
  std::int64_t real_steps_ = 0, sim_steps_ = 0, updates_ = 0, agent_simulated_samples_ = 0;
  double last_ve_loss_ = std::numeric_limits<double>::quiet_NaN();
  double best_avg40_ = -1;
  Snapshot best_;
  bool stopped_by_time_ = false;
  std::chrono::steady_clock::time_point start_;
};

}  // namespace imb::train
