#include "tools/train/ddpg.hpp"

#include <algorithm>

namespace imb::train {

Ddpg::Ddpg(const DdpgParams& p, int obs_dim, std::mt19937_64& init_rng)
    : p_(p),
      obs_dim_(obs_dim),
      actor_(mlp_shape(obs_dim, p.actor_hidden, 1, Activation::tanh)),
      critic_(mlp_shape(obs_dim + 1, p.critic_hidden, 1, Activation::identity)),
      actor_t_(actor_),
      critic_t_(critic_),
      critic2_(critic_),
      critic2_t_(critic_),
      actor_opt_(actor_.param_count(), AdamParams{p.actor_lr}),
      critic_opt_(critic_.param_count(), AdamParams{p.critic_lr}),
      critic2_opt_(p.twin_critics ? critic_.param_count() : 0, AdamParams{p.critic_lr}) {
  actor_.init(init_rng, p.final_init);
  critic_.init(init_rng, p.final_init);
  actor_t_ = actor_;
  critic_t_ = critic_;
  // Drawn after the DDPG networks, so plain DDPG's initialisation is unchanged.
  if (p.twin_critics) {
    critic2_.init(init_rng, p.final_init);
    critic2_t_ = critic2_;
  }
  if (p.target_noise > 0) smoothing_rng_.seed(init_rng());
}

void Ddpg::set_lr_scale(float scale) {
  lr_scale_ = scale;
  actor_opt_.set_lr(p_.actor_lr * scale);
  critic_opt_.set_lr(p_.critic_lr * scale);
  critic2_opt_.set_lr(p_.critic_lr * scale);
}

float Ddpg::act(const float* obs_norm) const {
  float a = 0;
  actor_.forward_one(obs_norm, &a);
  return a;
}

// The update in phases, each run in parts by the pool (one part without
// one): a part owns batch columns [c0, c0 + nc) in the column phases and one
// grad_plan() part of each network's parameters in the parameter phases, so
// every value is computed by one thread in the order one thread would
// (worker_pool.hpp); the phases are the points where a part needs another's
// results (a weight gradient sums over every column).
UpdateStats Ddpg::update(const Batch& b) {
  const int n = b.size();
  const int parts = pool_ ? pool_->size() : 1;
  critic_in_.resize(obs_dim_ + 1, n);
  target_in_.resize(obs_dim_ + 1, n);
  y_.resize(1, n);
  if (p_.target_noise > 0) {
    smoothing_.resize(1, n);
    for (int i = 0; i < n; ++i) {
      const auto e = static_cast<float>(p_.target_noise * smoothing_normal_(smoothing_rng_));
      smoothing_(0, i) = std::clamp(e, -p_.target_noise_clip, p_.target_noise_clip);
    }
  }
  actor_t_.begin_forward(b.next_obs);
  critic_t_.begin_forward(target_in_);
  if (p_.twin_critics) critic2_t_.begin_forward(target_in_);
  begin_critic_step(critic_, d_q_, resid_);
  if (p_.twin_critics) begin_critic_step(critic2_, d_q2_, resid2_);
  run_parts([&](int part) {
    const Range c = share_of(n, parts, part, Mlp::kColumnGrain, Mlp::kMinColumnShare);
    if (c.size() > 0) target_and_critic_deltas(b, c.begin, c.size());
  });
  // Critic target y = r + gamma * (1 - terminal) * Q'(s', mu'(s') [+ clipped noise]),
  // the critics' TD errors and deltas: done. The statistics sum over the batch.
  UpdateStats st;
  const float inv_n = 1.0f / static_cast<float>(n);
  st.mean_q = critic_.output().mean();
  st.critic_loss = resid_.squaredNorm() * inv_n;

  ++updates_;
  const bool actor_turn = updates_ % p_.policy_delay == 0;
  const auto& critic_plan = critic_.grad_plan(parts);
  const auto& critic2_plan = critic2_.grad_plan(parts);
  critic_opt_.begin_step();
  if (p_.twin_critics) critic2_opt_.begin_step();
  run_parts([&](int part) {
    const Mlp::GradPart& g = critic_plan[static_cast<std::size_t>(part)];
    critic_.param_grads(g);
    critic_opt_.step_range(critic_.params(), critic_.grads(), g.begin, g.end);
    if (p_.twin_critics) {
      const Mlp::GradPart& g2 = critic2_plan[static_cast<std::size_t>(part)];
      critic2_.param_grads(g2);
      critic2_opt_.step_range(critic2_.params(), critic2_.grads(), g2.begin, g2.end);
    }
  });
  if (actor_turn) actor_step(b, parts);
  return st;
}

void Ddpg::begin_critic_step(Mlp& critic, Matrix& d_q, Matrix& resid) {
  critic.begin_forward(critic_in_);
  d_q.resize(1, critic_in_.cols());
  resid.resize(1, critic_in_.cols());
  critic.begin_backward(d_q, false);
}

// Columns [c0, c0 + nc): the target y, then each critic's forward pass on
// (s, a), its TD error q - y (kept for the loss) and its deltas for the mean
// squared TD error.
void Ddpg::target_and_critic_deltas(const Batch& b, long c0, long nc) {
  target_in_.topRows(obs_dim_).middleCols(c0, nc) = b.next_obs.middleCols(c0, nc);
  actor_t_.forward_cols(c0, nc);
  auto action_t = target_in_.row(obs_dim_).segment(c0, nc);
  action_t = actor_t_.output().middleCols(c0, nc);
  if (p_.target_noise > 0)
    action_t = (action_t + smoothing_.middleCols(c0, nc)).cwiseMax(-1.0f).cwiseMin(1.0f);
  auto y = y_.middleCols(c0, nc);
  critic_t_.forward_cols(c0, nc);
  y = critic_t_.output().middleCols(c0, nc);
  if (p_.twin_critics) {
    critic2_t_.forward_cols(c0, nc);
    y = y.cwiseMin(critic2_t_.output().middleCols(c0, nc));
  }
  y = b.reward.middleCols(c0, nc) + p_.gamma * b.not_done.middleCols(c0, nc).cwiseProduct(y);

  critic_in_.topRows(obs_dim_).middleCols(c0, nc) = b.obs.middleCols(c0, nc);
  critic_in_.row(obs_dim_).segment(c0, nc) = b.action.middleCols(c0, nc);
  critic_deltas(critic_, d_q_, resid_, c0, nc);
  if (p_.twin_critics) critic_deltas(critic2_, d_q2_, resid2_, c0, nc);
}

void Ddpg::critic_deltas(Mlp& critic, Matrix& d_q, Matrix& resid, long c0, long nc) {
  const float inv_n = 1.0f / static_cast<float>(critic_in_.cols());
  critic.forward_cols(c0, nc);
  resid.middleCols(c0, nc) = critic.output().middleCols(c0, nc) - y_.middleCols(c0, nc);
  d_q.middleCols(c0, nc) = resid.middleCols(c0, nc) * (2.0f * inv_n);
  critic.backward_cols(c0, nc);
}

// Ascend Q1(s, mu(s)) through the (just updated) first critic, then the soft
// updates of every target on the same parameter parts.
void Ddpg::actor_step(const Batch& b, int parts) {
  const int n = b.size();
  const float inv_n = 1.0f / static_cast<float>(n);
  actor_.begin_forward(b.obs);
  critic_.begin_forward(critic_in_);
  d_q_.resize(1, n);
  critic_.begin_backward(d_q_, true);
  d_a_.resize(1, n);
  actor_.begin_backward(d_a_, false);
  run_parts([&](int part) {
    const Range c = share_of(n, parts, part, Mlp::kColumnGrain, Mlp::kMinColumnShare);
    if (c.size() == 0) return;
    actor_.forward_cols(c.begin, c.size());
    critic_in_.row(obs_dim_).segment(c.begin, c.size()) = actor_.output().middleCols(c.begin, c.size());
    critic_.forward_cols(c.begin, c.size());
    d_q_.middleCols(c.begin, c.size()).setConstant(-inv_n);
    critic_.backward_cols(c.begin, c.size());
    d_a_.middleCols(c.begin, c.size()) = critic_.input_grad().row(obs_dim_).segment(c.begin, c.size());
    actor_.backward_cols(c.begin, c.size());
  });
  const auto& actor_plan = actor_.grad_plan(parts);
  const auto& critic_plan = critic_.grad_plan(parts);
  const auto& critic2_plan = critic2_.grad_plan(parts);
  actor_opt_.begin_step();
  run_parts([&](int part) {
    const auto i = static_cast<std::size_t>(part);
    const Mlp::GradPart& g = actor_plan[i];
    actor_.param_grads(g);
    actor_opt_.step_range(actor_.params(), actor_.grads(), g.begin, g.end);
    soft_update(actor_t_, actor_, p_.tau, g.begin, g.end);
    soft_update(critic_t_, critic_, p_.tau, critic_plan[i].begin, critic_plan[i].end);
    if (p_.twin_critics) soft_update(critic2_t_, critic2_, p_.tau, critic2_plan[i].begin, critic2_plan[i].end);
  });
}

namespace {
std::vector<float> copy_of(const Mlp& m) { return {m.params(), m.params() + m.param_count()}; }
void restore(Mlp& m, const std::vector<float>& w) {
  if (w.size() == m.param_count()) std::copy(w.begin(), w.end(), m.params());
}
}  // namespace

Ddpg::Weights Ddpg::weights() const {
  Weights w{copy_of(actor_), copy_of(critic_), {}, copy_of(actor_t_), copy_of(critic_t_), {}};
  if (p_.twin_critics) {
    w.critic2 = copy_of(critic2_);
    w.critic2_t = copy_of(critic2_t_);
  }
  return w;
}

void Ddpg::set_weights(const Weights& w) {
  restore(actor_, w.actor);
  restore(critic_, w.critic);
  restore(actor_t_, w.actor_t);
  restore(critic_t_, w.critic_t);
  if (p_.twin_critics) {
    restore(critic2_, w.critic2);
    restore(critic2_t_, w.critic2_t);
  }
}

std::int64_t Ddpg::update_macs_per_sample() const {
  // A, C: forward MACs of actor and critic; A0, C0: their first layers, whose
  // input gradient is skipped when nobody needs it. Per sample:
  //   target: A + C; critic step: C fwd + C weight grads + (C - C0) input grads;
  //   actor step: A fwd + C fwd + C input grads (dQ/da) + A weight grads + (A - A0).
  const std::int64_t a = actor_.macs_per_sample(), c = critic_.macs_per_sample();
  const std::int64_t a0 = static_cast<std::int64_t>(actor_.layers()[0].in) * actor_.layers()[0].out;
  const std::int64_t c0 =
      static_cast<std::int64_t>(critic_.layers()[0].in) * critic_.layers()[0].out;
  return 4 * a - a0 + 6 * c - c0;
}

}  // namespace imb::train
