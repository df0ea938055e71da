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

UpdateStats Ddpg::update(const Batch& b) {
  const int n = b.size();
  critic_in_.resize(obs_dim_ + 1, n);
  target_in_.resize(obs_dim_ + 1, n);

  // Critic target y = r + gamma * (1 - terminal) * Q'(s', mu'(s') [+ clipped noise]),
  // with Q' the smaller of the two target critics under twin_critics.
  target_in_.topRows(obs_dim_) = b.next_obs;
  target_in_.row(obs_dim_) = actor_t_.forward(b.next_obs);
  if (p_.target_noise > 0) {
    smoothing_.resize(1, n);
    for (int i = 0; i < n; ++i) {
      const auto e = static_cast<float>(p_.target_noise * smoothing_normal_(smoothing_rng_));
      smoothing_(0, i) = std::clamp(e, -p_.target_noise_clip, p_.target_noise_clip);
    }
    target_in_.row(obs_dim_) = (target_in_.row(obs_dim_) + smoothing_).cwiseMax(-1.0f).cwiseMin(1.0f);
  }
  if (p_.twin_critics) {
    y_ = critic_t_.forward(target_in_);
    y_ = y_.cwiseMin(critic2_t_.forward(target_in_));
  } else {
    y_ = critic_t_.forward(target_in_);
  }
  y_ = b.reward + p_.gamma * b.not_done.cwiseProduct(y_);

  critic_in_.topRows(obs_dim_) = b.obs;
  critic_in_.row(obs_dim_) = b.action;
  UpdateStats st;
  critic_step(critic_, critic_opt_, &st);
  if (p_.twin_critics) critic_step(critic2_, critic2_opt_, nullptr);

  ++updates_;
  if (updates_ % p_.policy_delay == 0) {
    actor_step(b);
    soft_update(actor_t_, actor_, p_.tau);
    soft_update(critic_t_, critic_, p_.tau);
    if (p_.twin_critics) soft_update(critic2_t_, critic2_, p_.tau);
  }
  return st;
}

// One step on the mean squared TD error against y_ (critic_in_ holds s, a).
void Ddpg::critic_step(Mlp& critic, Adam& opt, UpdateStats* st) {
  const float inv_n = 1.0f / static_cast<float>(critic_in_.cols());
  const Matrix& q = critic.forward(critic_in_);
  d_q_ = q - y_;
  if (st != nullptr) {
    st->mean_q = q.mean();
    st->critic_loss = d_q_.squaredNorm() * inv_n;
  }
  d_q_ *= 2.0f * inv_n;
  critic.zero_grads();
  critic.backward(d_q_, true, false);
  opt.step(critic.params(), critic.grads());
}

// Ascend Q1(s, mu(s)) through the (just updated) first critic.
void Ddpg::actor_step(const Batch& b) {
  const int n = b.size();
  const float inv_n = 1.0f / static_cast<float>(n);
  const Matrix& a = actor_.forward(b.obs);
  critic_in_.row(obs_dim_) = a;
  critic_.forward(critic_in_);
  d_q_.setConstant(1, n, -inv_n);
  const Matrix& d_in = critic_.backward(d_q_, false, true);
  d_a_ = d_in.row(obs_dim_);
  actor_.zero_grads();
  actor_.backward(d_a_, true, false);
  actor_opt_.step(actor_.params(), actor_.grads());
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
