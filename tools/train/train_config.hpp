#pragma once
// Every setting of `imb train`, with its default. The variant fixes WHICH
// components run (VE, SR kind, SEB, PT); the keys below only set their
// parameters. Sources, later wins: defaults, --config FILE (TOML), --set
// key=value, then the dedicated flags (--seed, --episodes, ...).
// docs/trainer.md gives the reason for every default.
#include <cstdint>
#include <string>
#include <vector>

#include "tools/plant/cartpole.hpp"
#include "tools/plant/lqr.hpp"
#include "tools/train/ddpg.hpp"
#include "tools/train/noise.hpp"
#include "tools/train/schedule.hpp"
#include "tools/train/virtual_env.hpp"

namespace imb::train {

struct Variant {
  std::string name;
  bool ve = false;
  SrKind sr = SrKind::none;
  bool seb = false;
  bool pt = false;
};

// ddpg | mb-const | mb-var | mb-var-seb | imb; throws std::invalid_argument otherwise.
Variant variant_by_name(const std::string& name);

struct TrainConfig {
  // [run]
  std::string variant = "imb";
  std::int64_t seed = 10;
  int episodes = 500;  // real episodes
  double max_minutes = 0;        // 0 = no guard
  bool record_wall_time = true;  // false writes wall_s = 0 (bit-identical CSVs)
  // [plant]
  plant::CartPoleParams plant;
  // [obs] fixed normalisation: n = s / scale (the plant's known ranges)
  float obs_scale[kObsDim] = {2.4f, 3.0f, 0.2095f, 3.5f};
  // [ddpg]
  DdpgParams ddpg;
  int batch = 256;
  double updates_per_step = 4.0;       // gradient updates per environment step
  int min_updates_per_episode = 200;   // floor; short early episodes still train
  int max_updates_per_episode = 1000;  // cap; long episodes of a good policy
  int learning_starts = 256;          // real transitions before the first update
  int warmup_steps = 0;               // uniform random actions at the start
  int buffer_capacity = 1000000;
  float reward_scale = 1.0f;
  // [noise]
  NoiseParams noise;
  // [ve]
  VeParams ve;
  int ve_batch = 256;
  int ve_train_steps = 200;           // Adam steps after every real episode
  int ve_min_transitions = 500;       // no simulated episode before this many real transitions
  // [sim]
  int sim_horizon = 200;              // simulated-episode length bound (VE validity)
  std::string sim_start = "buffer";   // buffer: start from a stored real state; reset: plant reset
  // [sr] (kind comes from the variant)
  SrParams sr;
  // [seb]
  double seb_capacity_fraction = 0.15;  // of buffer_capacity
  double seb_max_batch_fraction = 0.25;
  // [pt]
  PtParams pt;
  // [export]
  int bridge_horizon_steps = 50;
  plant::LqrWeights lqr;
};

// Applies one "section.key" = text value; throws std::invalid_argument with
// a clear message for an unknown key or a bad value.
void set_config_value(TrainConfig& c, const std::string& key, const std::string& value);
// Reads a TOML file into c (only the keys it contains); throws on errors.
void load_config_file(TrainConfig& c, const std::string& path);
// Full resolved configuration as TOML text (every key).
std::string config_to_toml(const TrainConfig& c);
// Checks ranges and the variant; throws std::invalid_argument.
void validate_config(const TrainConfig& c);
std::vector<std::string> config_keys();

}  // namespace imb::train
