#pragma once
// DDPG (Lillicrap et al. 2016): deterministic actor, Q critic, target copies
// of both with Polyak (soft) updates, Adam. One update() is one critic step
// and one actor step on the same mini-batch, then both soft updates.
// With the TD3 options: critic steps on both critics every update; the actor
// step (through critic 1) and all soft updates every policy_delay-th update.
#include <random>
#include <vector>

#include "sim/det_math.hpp"
#include "tools/train/adam.hpp"
#include "tools/train/mlp.hpp"
#include "tools/train/replay_buffer.hpp"
#include "tools/train/worker_pool.hpp"

namespace imb::train {

struct DdpgParams {
  std::vector<int> actor_hidden{64, 64};
  std::vector<int> critic_hidden{64, 64};
  float actor_lr = 1e-3f;
  float critic_lr = 1e-3f;
  float gamma = 0.995f;
  float tau = 0.005f;
  float final_init = 3e-3f;  // output-layer init range (actor and critic)
  // TD3's corrections (Fujimoto et al. 2018), each off by default (plain DDPG):
  bool twin_critics = false;   // two critics; the target takes their minimum
  float target_noise = 0.0f;   // target-policy smoothing sigma (TD3: 0.2); 0 = off
  float target_noise_clip = 0.5f;
  int policy_delay = 1;        // actor and target updates every n-th update (TD3: 2)
};

struct UpdateStats {
  float critic_loss = 0;
  float mean_q = 0;
};

class Ddpg {
 public:
  // Networks for obs_dim-channel observations.
  Ddpg(const DdpgParams& p, int obs_dim, std::mt19937_64& init_rng);

  // Deterministic action for one NORMALISED observation, in [-1, 1].
  float act(const float* obs_norm) const;
  UpdateStats update(const Batch& b);
  // Runs update() on the pool's threads (nullptr: on the calling one); the
  // results are the same bits for any pool size. The pool must outlive its use.
  void set_pool(WorkerPool* pool) { pool_ = pool; }

  Mlp& actor() { return actor_; }
  const Mlp& actor() const { return actor_; }
  Mlp& critic() { return critic_; }
  const Mlp& critic() const { return critic_; }
  // Actor, critics and their targets, for a validated checkpoint to restore.
  struct Weights {
    std::vector<float> actor, critic, critic2, actor_t, critic_t, critic2_t;
  };
  Weights weights() const;
  void set_weights(const Weights& w);
  const Mlp& actor_target() const { return actor_t_; }
  const Mlp& critic_target() const { return critic_t_; }
  const DdpgParams& params() const { return p_; }
  // Actor and critic learning rates = the configured ones x scale (1 = as configured).
  void set_lr_scale(float scale);
  float lr_scale() const { return lr_scale_; }
  // MACs of one update() per batch sample, counting forward and backward
  // matmuls (backward = 2x forward when weight and input gradients are needed).
  std::int64_t update_macs_per_sample() const;

 private:
  DdpgParams p_;
  int obs_dim_;
  void begin_critic_step(Mlp& critic, Matrix& d_q, Matrix& resid);
  void target_and_critic_deltas(const Batch& b, long c0, long nc);
  void critic_deltas(Mlp& critic, Matrix& d_q, Matrix& resid, long c0, long nc);
  void actor_step(const Batch& b, int parts);
  template <class Job>
  void run_parts(Job&& job) {
    if (pool_) pool_->run(job);
    else job(0);
  }

  Mlp actor_, critic_, actor_t_, critic_t_;
  Mlp critic2_, critic2_t_;  // used only with twin_critics
  Adam actor_opt_, critic_opt_, critic2_opt_;
  Matrix critic_in_, target_in_, y_, d_q_, d_a_, smoothing_;
  Matrix resid_, d_q2_, resid2_;  // TD errors (critic 1, 2), critic 2's deltas
  WorkerPool* pool_ = nullptr;
  std::mt19937_64 smoothing_rng_;
  det::StandardNormal smoothing_normal_;
  std::int64_t updates_ = 0;
  float lr_scale_ = 1.0f;
};

}  // namespace imb::train
