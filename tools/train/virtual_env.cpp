#include "tools/train/virtual_env.hpp"

#include <stdexcept>

namespace imb::train {

VirtualEnv::VirtualEnv(const VeParams& p, const ObsNormaliser& norm, std::mt19937_64& init_rng)
    : p_(p),
      norm_(norm),
      dim_(norm.dim),
      net_(mlp_shape(dim_ + 1, p.hidden, dim_, Activation::identity)),
      opt_(net_.param_count(), AdamParams{p.lr}) {
  // Full fan-in range for the output too: the VE is a regression net, not a policy.
  net_.init(init_rng, 1.0f / std::sqrt(static_cast<float>(p.hidden.empty() ? dim_ + 1 : p.hidden.back())));
  if (static_cast<int>(p_.delta_scale.size()) != dim_)
    throw std::invalid_argument("VirtualEnv: ve.delta_scale needs one entry per observation channel");
}

float VirtualEnv::residual(const Batch& b) {
  const int n = b.size();
  in_.resize(dim_ + 1, n);
  in_.topRows(dim_) = b.obs;
  in_.row(dim_) = b.action;
  const Matrix& out = net_.forward(in_);
  d_out_.resize(dim_, n);
  for (int k = 0; k < dim_; ++k) {
    // Normalised obs differ by (s' - s) * obs_scale; convert to delta units.
    const float to_delta = p_.delta_scale[k] / norm_.scale[k];
    d_out_.row(k) = out.row(k) - (b.next_obs.row(k) - b.obs.row(k)) * to_delta;
  }
  return d_out_.squaredNorm() / static_cast<float>(n * dim_);
}

float VirtualEnv::loss(const Batch& b) { return residual(b); }

float VirtualEnv::train_step(const Batch& b) {
  const int n = b.size();
  const float loss = residual(b);
  d_out_ *= 2.0f / static_cast<float>(n * dim_);
  net_.zero_grads();
  net_.backward(d_out_, true, false);
  opt_.step(net_.params(), net_.grads());
  trained_samples_ += n;
  trained_simulated_ += b.simulated;
  trained_validation_ += b.validation;
  return loss;
}

void VirtualEnv::predict_delta(const Obs& s, double action, float* delta) const {
  float in[kMaxObsDim + 1];
  for (int k = 0; k < dim_; ++k)
    in[k] = (static_cast<float>(s[static_cast<std::size_t>(k)]) - norm_.offset[k]) * norm_.scale[k];
  in[dim_] = static_cast<float>(plant::clamp_action(action));
  net_.forward_one(in, delta);
}

Obs VirtualEnv::advance(const Obs& s, const float* delta) const {
  Obs next{};
  for (int k = 0; k < dim_; ++k)
    next[static_cast<std::size_t>(k)] = s[static_cast<std::size_t>(k)] + delta[k] / p_.delta_scale[static_cast<std::size_t>(k)];
  return next;
}

Obs VirtualEnv::predict(const Obs& s, double action) const {
  float delta[kMaxObsDim];
  predict_delta(s, action, delta);
  return advance(s, delta);
}

const Matrix& VirtualEnv::predict_delta(const Batch& b) {
  in_.resize(dim_ + 1, b.size());
  in_.topRows(dim_) = b.obs;
  in_.row(dim_) = b.action;
  return net_.forward(in_);
}

void VirtualEnv::true_delta(const Batch& b, Matrix& out) const {
  out.resize(dim_, b.size());
  for (int k = 0; k < dim_; ++k)
    out.row(k) = (b.next_obs.row(k) - b.obs.row(k)) * (p_.delta_scale[k] / norm_.scale[k]);
}

}  // namespace imb::train
