#pragma once
// The train tests' starting point: a short run on small batches whose
// buffers fill and whose VE trains within its first episodes. Each test sets
// what it is about on top (budgets, SR, horizons, evaluation).
#include <cstdint>
#include <string>

#include "tools/train/train_config.hpp"

namespace imb::train {

inline TrainConfig small_test_run(const std::string& variant, std::int64_t seed, int episodes) {
  TrainConfig c;
  c.variant = variant;
  c.seed = seed;
  c.episodes = episodes;
  c.learning_starts = 64;
  c.ve_min_transitions = 64;
  c.ve_batch = 64;
  return c;
}

}  // namespace imb::train
