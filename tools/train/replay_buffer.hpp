#pragma once
// Fixed-capacity ring buffer of transitions (s, a, r, s', terminal) in
// structure-of-arrays form, plus the mini-batch it fills. Each transition
// records whether it was simulated, so that consumers can prove which data
// they trained on (the SEB isolation test counts simulated samples).
#include <cstdint>
#include <random>
#include <vector>

#include "tools/train/mlp.hpp"
#include "tools/train/train_plant.hpp"
#include "tools/train/worker_pool.hpp"

namespace imb::train {

// The first dim entries of obs and next_obs are the plant's observation.
struct Transition {
  float obs[kMaxObsDim];       // physical units
  float action;                // [-1, 1]
  float reward;
  float next_obs[kMaxObsDim];  // physical units
  bool terminal;            // true terminal state (no bootstrap); never a time limit
  bool simulated;           // produced by the VE
  bool validation = false;  // held out of every VE member's training (ve.validation_share)
};

class ReplayBuffer {
 public:
  // Transitions of `dim`-channel observations.
  ReplayBuffer(std::size_t capacity, int dim);
  int dim() const { return dim_; }
  void add(const Transition& t);
  std::size_t size() const { return size_; }
  std::size_t capacity() const { return capacity_; }
  std::int64_t simulated_count() const;  // simulated transitions currently stored
  const float* obs(std::size_t i) const { return &obs_[i * static_cast<std::size_t>(dim_)]; }
  const float* next_obs(std::size_t i) const { return &next_obs_[i * static_cast<std::size_t>(dim_)]; }
  float action(std::size_t i) const { return action_[i]; }
  float reward(std::size_t i) const { return reward_[i]; }
  bool terminal(std::size_t i) const { return terminal_[i] != 0; }
  bool simulated(std::size_t i) const { return simulated_[i] != 0; }
  bool validation(std::size_t i) const { return validation_[i] != 0; }
  std::size_t validation_size() const { return validation_size_; }  // held-out transitions stored
  // Storage index of the k-th most recent transition (k = 0: the newest); k < size().
  std::size_t recent(std::size_t k) const { return (next_ + capacity_ - 1 - k) % capacity_; }

 private:
  std::size_t capacity_, size_ = 0, next_ = 0, validation_size_ = 0;
  int dim_;
  std::vector<float> obs_, next_obs_, action_, reward_;
  std::vector<std::uint8_t> terminal_, simulated_, validation_;
};

// Observation normalisation with fixed, known ranges: n = (s - offset) * scale,
// for the first dim channels (identity until set).
struct ObsNormaliser {
  ObsNormaliser() { scale.fill(1.0f); }
  explicit ObsNormaliser(int d) : ObsNormaliser() { dim = d; }
  int dim = 0;
  std::array<float, kMaxObsDim> offset{};
  std::array<float, kMaxObsDim> scale;
};

// A mini-batch, normalised, as network inputs (features x batch).
struct Batch {
  Matrix obs;       // dim x B, normalised
  Matrix action;    // 1 x B
  Matrix reward;    // 1 x B
  Matrix next_obs;  // dim x B, normalised
  Matrix not_done;  // 1 x B: 0 for terminal transitions, else 1
  int simulated = 0;  // how many of the B columns came from simulated transitions
  int validation = 0;  // ... and from held-out (validation) ones
  std::vector<std::size_t> drawn;  // sample_into's scratch: the drawn storage indices
  void resize(int b, int dim);
  int size() const { return static_cast<int>(obs.cols()); }
};

// Fills `out` (resized to count columns) with the count most recent
// transitions of `buf`, oldest first.
void recent_into(const ReplayBuffer& buf, const ObsNormaliser& norm, int count, Batch& out);

// Fills columns [first, first + count) of `out` with uniform draws (with
// replacement) from `buf`. `buf` must be non-empty when count > 0. With a
// pool, the draws are the same (one thread, in order) and the pool's threads
// copy the drawn transitions' columns.
void sample_into(const ReplayBuffer& buf, const ObsNormaliser& norm, std::mt19937_64& rng,
                 int first, int count, Batch& out, WorkerPool* pool = nullptr);
// The same, skipping held-out (validation) transitions by drawing again: with
// none stored it draws exactly as sample_into. `buf` must hold a training one.
void sample_training_into(const ReplayBuffer& buf, const ObsNormaliser& norm, std::mt19937_64& rng,
                          int first, int count, Batch& out, WorkerPool* pool = nullptr);

}  // namespace imb::train
