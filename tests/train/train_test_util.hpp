#pragma once
// Shared by the train tests: the starting configuration, and the export of a
// trainer's current networks.
#include <algorithm>
#include <cstdint>
#include <string>

#include "sim/lqr.hpp"
#include "tools/train/export_blob.hpp"
#include "tools/train/train_config.hpp"
#include "tools/train/trainer.hpp"

namespace imb::train {

// A short run on small batches whose buffers fill and whose VE trains within
// its first episodes. Each test sets what it is about on top (budgets, SR,
// horizons, evaluation).
inline TrainConfig small_test_run(TrainConfig c, const std::string& variant, std::int64_t seed, int episodes) {
  c.variant = variant;
  c.seed = seed;
  c.episodes = episodes;
  c.learning_starts = 64;
  c.ve_min_transitions = 64;
  c.ve_batch = 64;
  return c;
}
inline TrainConfig small_test_run(const std::string& variant, std::int64_t seed, int episodes) {
  return small_test_run(TrainConfig{}, variant, seed, episodes);
}

// Smaller still, for a plant's every-variant tests: few updates an episode, a
// VE trained in a few steps, short horizons and a two-episode gate.
inline TrainConfig tiny_test_run(const std::string& plant, const std::string& variant, std::int64_t seed,
                                 int episodes) {
  TrainConfig c = small_test_run(TrainConfig(plant), variant, seed, episodes);
  c.record_wall_time = false;
  c.ve_train_steps = 20;
  c.batch = 64;
  c.sim_horizon = 30;
  c.max_updates_per_episode = 30;
  c.min_updates_per_episode = 10;
  c.gate.episodes = 2;
  return c;
}

// The trainer's current actor and VE as export inputs (imb train exports
// snapshots instead: tools/train/train_run.cpp).
inline ExportInputs current_export_inputs(const Trainer& t) {
  ExportInputs in;
  in.actor = &t.agent().actor();
  in.ve = &t.ve()->net();
  in.ve_params = t.ve()->params();
  in.obs_norm = t.normaliser();
  in.fallback_weights = fallback_weights(t.config());
  return in;
}

// The trainer's current actor and fallback only (ddpg runs have no VE).
inline ExportInputs current_export_inputs_without_ve(const Trainer& t) {
  ExportInputs in;
  in.actor = &t.agent().actor();
  in.obs_norm = t.normaliser();
  in.fallback_weights = fallback_weights(t.config());
  return in;
}

// The trainer's observation of a cart-pole state (its observation is its state).
inline Obs obs_of(const imb::plant::CartPoleState& s) {
  Obs o{};
  const auto a = imb::plant::as_array(s);
  std::copy(a.begin(), a.end(), o.begin());
  return o;
}

}  // namespace imb::train
