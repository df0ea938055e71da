#pragma once
// The virtual environment (VE) of the paper, section 3-1: a network
// phi(s, a) -> s' trained with loss (7), E[(s' - phi(s, a))^2], on transitions
// drawn from the buffer it is given. Here phi predicts the CHANGE of state in
// normalised units (residual: s' = s + delta / delta_scale), which is the
// same loss with per-dimension weights delta_scale^2: the physical state
// changes of the dimensions differ by orders of magnitude.
// It counts every simulated transition it was trained on: with the SEB that
// count must stay zero (paper section 3-3).
#include <cstdint>
#include <random>
#include <vector>

#include "tools/train/adam.hpp"
#include "tools/train/mlp.hpp"
#include "tools/train/replay_buffer.hpp"
#include "tools/train/worker_pool.hpp"

namespace imb::train {

struct VeParams {
  std::vector<int> hidden{64, 64};
  float lr = 1e-3f;
  // Normalised target = (s' - s) * delta_scale, one per channel; the
  // plant's defaults are ~ 1 / typical |delta| (sim/<plant>.hpp).
  std::vector<float> delta_scale;
};

class VirtualEnv {
 public:
  VirtualEnv(const VeParams& p, const ObsNormaliser& norm, std::mt19937_64& init_rng);

  // One Adam step on a batch; returns the loss (mean over batch and dims).
  // On the pool's threads when one is set (the same bits: worker_pool.hpp).
  float train_step(const Batch& b);
  void set_pool(WorkerPool* pool) { pool_ = pool; }
  // The Adam step size from now on (imb ve fit anneals it; the trainer never changes it).
  void set_lr(float lr) { opt_.set_lr(lr); }
  // The same loss on a batch without training on it (held-out error).
  float loss(const Batch& b);
  // s' for one physical observation and action.
  Obs predict(const Obs& s, double action) const;
  // The network's output for one state and action: the predicted change in
  // normalised delta units ((s' - s) * delta_scale), and s' from such a change.
  void predict_delta(const Obs& s, double action, float* delta) const;
  Obs advance(const Obs& s, const float* delta) const;
  int dim() const { return dim_; }
  // Batched: predicted and true changes of a batch, in normalised delta units
  // (dim x batch); the prediction is valid until the next call.
  const Matrix& predict_delta(const Batch& b);
  void true_delta(const Batch& b, Matrix& out) const;

  const Mlp& net() const { return net_; }
  Mlp& net() { return net_; }
  const VeParams& params() const { return p_; }
  const ObsNormaliser& normaliser() const { return norm_; }
  std::int64_t trained_samples() const { return trained_samples_; }
  std::int64_t trained_simulated_samples() const { return trained_simulated_; }
  std::int64_t trained_validation_samples() const { return trained_validation_; }  // held-out ones: must stay 0

 private:
  VeParams p_;
  ObsNormaliser norm_;
  int dim_;
  Mlp net_;
  Adam opt_;
  float residual(const Batch& b);  // fills d_out_, returns the loss

  Matrix in_, d_out_, resid_;
  WorkerPool* pool_ = nullptr;
  std::int64_t trained_samples_ = 0, trained_simulated_ = 0, trained_validation_ = 0;
};

}  // namespace imb::train
