#include "tools/train/replay_buffer.hpp"

#include <stdexcept>

namespace imb::train {

ReplayBuffer::ReplayBuffer(std::size_t capacity, int dim)
    : capacity_(capacity),
      dim_(dim),
      obs_(capacity * static_cast<std::size_t>(dim)),
      next_obs_(capacity * static_cast<std::size_t>(dim)),
      action_(capacity),
      reward_(capacity),
      terminal_(capacity),
      simulated_(capacity),
      validation_(capacity) {
  if (capacity == 0) throw std::invalid_argument("ReplayBuffer: capacity must be > 0");
  if (dim < 1 || dim > kMaxObsDim) throw std::invalid_argument("ReplayBuffer: observation dim out of range");
}

void ReplayBuffer::add(const Transition& t) {
  const std::size_t i = next_;
  const auto d = static_cast<std::size_t>(dim_);
  for (std::size_t k = 0; k < d; ++k) {
    obs_[i * d + k] = t.obs[k];
    next_obs_[i * d + k] = t.next_obs[k];
  }
  action_[i] = t.action;
  reward_[i] = t.reward;
  terminal_[i] = t.terminal ? 1 : 0;
  simulated_[i] = t.simulated ? 1 : 0;
  if (size_ == capacity_ && validation_[i] != 0) --validation_size_;  // overwritten
  validation_[i] = t.validation ? 1 : 0;
  if (t.validation) ++validation_size_;
  next_ = (next_ + 1) % capacity_;
  if (size_ < capacity_) ++size_;
}

std::int64_t ReplayBuffer::simulated_count() const {
  std::int64_t n = 0;
  for (std::size_t i = 0; i < size_; ++i) n += simulated_[i];
  return n;
}

void Batch::resize(int b, int dim) {
  obs.resize(dim, b);
  action.resize(1, b);
  reward.resize(1, b);
  next_obs.resize(dim, b);
  not_done.resize(1, b);
}

namespace {
void copy_column(const ReplayBuffer& buf, const ObsNormaliser& norm, std::size_t i, int c, Batch& out) {
  const float* s = buf.obs(i);
  const float* s2 = buf.next_obs(i);
  for (int k = 0; k < buf.dim(); ++k) {
    out.obs(k, c) = (s[k] - norm.offset[k]) * norm.scale[k];
    out.next_obs(k, c) = (s2[k] - norm.offset[k]) * norm.scale[k];
  }
  out.action(0, c) = buf.action(i);
  out.reward(0, c) = buf.reward(i);
  out.not_done(0, c) = buf.terminal(i) ? 0.0f : 1.0f;
  out.simulated += buf.simulated(i) ? 1 : 0;
  out.validation += buf.validation(i) ? 1 : 0;
}
}  // namespace

void recent_into(const ReplayBuffer& buf, const ObsNormaliser& norm, int count, Batch& out) {
  if (count < 1 || static_cast<std::size_t>(count) > buf.size())
    throw std::logic_error("recent_into: count out of range");
  out.resize(count, buf.dim());
  out.simulated = 0;
  out.validation = 0;
  for (int c = 0; c < count; ++c) copy_column(buf, norm, buf.recent(static_cast<std::size_t>(count - 1 - c)), c, out);
}

namespace {
// Copies the transitions drawn into out.drawn to columns [first, first + count).
void copy_drawn(const ReplayBuffer& buf, const ObsNormaliser& norm, int first, int count, Batch& out,
                WorkerPool* pool) {
  const int parts = pool ? pool->size() : 1;
  if (parts == 1) pool = nullptr;
  const auto copy_share = [&](int part) {
    // 16 columns: whole cache lines of the one-row matrices per part.
    const Range r = share_of(count, parts, part, 16, 64);  // a smaller copy is not worth a dispatch
    for (long c = r.begin; c < r.end; ++c) {
      const std::size_t i = out.drawn[static_cast<std::size_t>(c)];
      const int col = first + static_cast<int>(c);
      const float* s = buf.obs(i);
      const float* s2 = buf.next_obs(i);
      for (int k = 0; k < buf.dim(); ++k) {
        out.obs(k, col) = (s[k] - norm.offset[k]) * norm.scale[k];
        out.next_obs(k, col) = (s2[k] - norm.offset[k]) * norm.scale[k];
      }
      out.action(0, col) = buf.action(i);
      out.reward(0, col) = buf.reward(i);
      out.not_done(0, col) = buf.terminal(i) ? 0.0f : 1.0f;
    }
  };
  if (pool && share_of(count, parts, 1, 16, 64).size() > 0) pool->run(copy_share);
  else copy_share(0);
  for (int c = 0; c < count; ++c) {
    const std::size_t i = out.drawn[static_cast<std::size_t>(c)];
    out.simulated += buf.simulated(i) ? 1 : 0;
    out.validation += buf.validation(i) ? 1 : 0;
  }
}
}  // namespace

void sample_into(const ReplayBuffer& buf, const ObsNormaliser& norm, std::mt19937_64& rng,
                 int first, int count, Batch& out, WorkerPool* pool) {
  if (count <= 0) return;
  if (buf.size() == 0) throw std::logic_error("sample_into: empty buffer");
  std::uniform_int_distribution<std::size_t> pick(0, buf.size() - 1);
  out.drawn.resize(static_cast<std::size_t>(count));
  for (auto& i : out.drawn) i = pick(rng);
  copy_drawn(buf, norm, first, count, out, pool);
}

void sample_training_into(const ReplayBuffer& buf, const ObsNormaliser& norm, std::mt19937_64& rng,
                          int first, int count, Batch& out, WorkerPool* pool) {
  if (count <= 0) return;
  if (buf.size() <= buf.validation_size()) throw std::logic_error("sample_training_into: no training transition");
  std::uniform_int_distribution<std::size_t> pick(0, buf.size() - 1);
  out.drawn.resize(static_cast<std::size_t>(count));
  for (auto& i : out.drawn) {
    i = pick(rng);
    while (buf.validation(i)) i = pick(rng);
  }
  copy_drawn(buf, norm, first, count, out, pool);
}

}  // namespace imb::train
