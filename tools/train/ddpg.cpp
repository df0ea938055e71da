#include "tools/train/ddpg.hpp"

namespace imb::train {

Ddpg::Ddpg(const DdpgParams& p, std::mt19937_64& init_rng)
    : p_(p),
      actor_(mlp_shape(kObsDim, p.actor_hidden, 1, Act::tanh)),
      critic_(mlp_shape(kObsDim + 1, p.critic_hidden, 1, Act::identity)),
      actor_t_(actor_),
      critic_t_(critic_),
      actor_opt_(actor_.param_count(), AdamParams{p.actor_lr}),
      critic_opt_(critic_.param_count(), AdamParams{p.critic_lr}) {
  actor_.init(init_rng, p.final_init);
  critic_.init(init_rng, p.final_init);
  actor_t_ = actor_;
  critic_t_ = critic_;
}

float Ddpg::act(const float* obs_norm) const {
  float a = 0;
  actor_.forward_one(obs_norm, &a);
  return a;
}

UpdateStats Ddpg::update(const Batch& b) {
  const int n = b.size();
  const float inv_n = 1.0f / static_cast<float>(n);
  critic_in_.resize(kObsDim + 1, n);
  target_in_.resize(kObsDim + 1, n);

  // Critic target y = r + gamma * (1 - terminal) * Q'(s', mu'(s')).
  target_in_.topRows(kObsDim) = b.next_obs;
  target_in_.row(kObsDim) = actor_t_.forward(b.next_obs);
  const Matrix& q_next = critic_t_.forward(target_in_);
  y_ = b.reward + p_.gamma * b.not_done.cwiseProduct(q_next);

  // Critic step on the mean squared TD error.
  critic_in_.topRows(kObsDim) = b.obs;
  critic_in_.row(kObsDim) = b.action;
  const Matrix& q = critic_.forward(critic_in_);
  UpdateStats st;
  st.mean_q = q.mean();
  d_q_ = q - y_;
  st.critic_loss = d_q_.squaredNorm() * inv_n;
  d_q_ *= 2.0f * inv_n;
  critic_.zero_grads();
  critic_.backward(d_q_, true, false);
  critic_opt_.step(critic_.params(), critic_.grads());

  // Actor step: ascend Q(s, mu(s)) through the (just updated) critic.
  const Matrix& a = actor_.forward(b.obs);
  critic_in_.row(kObsDim) = a;
  critic_.forward(critic_in_);
  d_q_.setConstant(1, n, -inv_n);
  const Matrix& d_in = critic_.backward(d_q_, false, true);
  d_a_ = d_in.row(kObsDim);
  actor_.zero_grads();
  actor_.backward(d_a_, true, false);
  actor_opt_.step(actor_.params(), actor_.grads());

  soft_update(actor_t_, actor_, p_.tau);
  soft_update(critic_t_, critic_, p_.tau);
  return st;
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
