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

// residual(), the backward pass and Adam in parts: batch columns, then
// parameter parts (as Ddpg::update).
float VirtualEnv::train_step(const Batch& b) {
  const int n = b.size();
  const int parts = pool_ ? pool_->size() : 1;
  in_.resize(dim_ + 1, n);
  resid_.resize(dim_, n);
  d_out_.resize(dim_, n);
  net_.begin_forward(in_);
  net_.begin_backward(d_out_, false);
  const float scale = 2.0f / static_cast<float>(n * dim_);
  const auto columns = [&](int part) {
    const Range c = share_of(n, parts, part, Mlp::kColumnGrain, Mlp::kMinColumnShare);
    if (c.size() == 0) return;
    in_.topRows(dim_).middleCols(c.begin, c.size()) = b.obs.middleCols(c.begin, c.size());
    in_.row(dim_).segment(c.begin, c.size()) = b.action.middleCols(c.begin, c.size());
    net_.forward_cols(c.begin, c.size());
    const Matrix& out = net_.output();
    for (int k = 0; k < dim_; ++k) {
      const float to_delta = p_.delta_scale[k] / norm_.scale[k];  // as residual()
      resid_.row(k).segment(c.begin, c.size()) =
          out.row(k).segment(c.begin, c.size()) -
          (b.next_obs.row(k).segment(c.begin, c.size()) - b.obs.row(k).segment(c.begin, c.size())) * to_delta;
    }
    d_out_.middleCols(c.begin, c.size()) = resid_.middleCols(c.begin, c.size()) * scale;
    net_.backward_cols(c.begin, c.size());
  };
  const auto& plan = net_.grad_plan(parts);
  const auto params = [&](int part) {
    const Mlp::GradPart& g = plan[static_cast<std::size_t>(part)];
    net_.param_grads(g);
    opt_.step_range(net_.params(), net_.grads(), g.begin, g.end);
  };
  if (pool_) pool_->run(columns);
  else columns(0);
  const float loss = resid_.squaredNorm() / static_cast<float>(n * dim_);
  opt_.begin_step();
  if (pool_) pool_->run(params);
  else params(0);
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
