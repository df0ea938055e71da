#pragma once
// Every setting of `imb train`, with its default. The variant fixes WHICH
// components run (VE, SR kind, SEB, PT); the keys below only set their
// parameters. Sources, later wins: defaults, --config FILE (TOML), --set
// key=value, then the dedicated flags (--seed, --episodes, ...).
// docs/trainer.md gives the reason for every default.
#include <cstdint>
#include <string>
#include <vector>

#include "sim/plant_sim.hpp"
#include "tools/train/ddpg.hpp"
#include "tools/train/noise.hpp"
#include "tools/train/schedule.hpp"
#include "tools/train/virtual_env.hpp"

namespace imb::train {

// The largest run seed (run.seed, train --seed, sweep --seeds): run folders,
// sweeps and reports hold a seed as an int, so a larger one would wrap there
// (4294967306 read back as 10) and two runs would claim the same seed.
inline constexpr int kMaxSeed = 2147483647;

// Which components run. The first five are the paper's ablation, exactly as
// specified; the rest add this project's improvements (docs/trainer.md).
struct Variant {
  std::string name;
  bool ve = false;
  SrKind sr = SrKind::none;
  bool seb = false;
  bool pt = false;
  bool gate = false;           // deploy only VE-validated actors, restore on collapse
  bool rollouts = false;       // short branched VE rollouts from real states (MBPO)
  bool td3 = false;            // twin critics, target smoothing, delayed actor
  bool per_real_step = false;  // updates = budget.updates_per_real_step x real steps
  bool matched = false;        // per-episode budget x budget.matched_factor (ddpg-matched)
  bool ensemble = false;       // ve.ensemble members, a held-out split, the disagreement cut
  bool error_sr = false;       // eq. (8)'s rise gated on the VE's error (sr.error_gated)
};

// A component the variant table switches, turned on or off for any variant by
// a key (td3.enabled, budget.per_real_step); `by_variant` keeps the table's choice.
enum class VariantSwitch { by_variant, on, off };

// One of variant_names(); throws std::invalid_argument otherwise.
Variant variant_by_name(const std::string& name);
const std::vector<std::string>& variant_names();

// [gate] The deployment gate: the learner replaces the deployed actor only
// after K full-length VE episodes (training noise) score at least as well
// as the deployed actor on the same starts and noise.
struct GateParams {
  int episodes = 5;               // K
  int horizon = 0;                // VE episode length; 0 = plant.max_steps
  double restore_below = 0.9;     // a real episode below this x the best score restores the best
  // The gate arms once an actor's real episode measured this much (the plant's
  // episode measure, sim/<plant>.hpp: e.g. its length or its return; default: the plant's).
  double arm_score = 1000;
};

// [rollout] Branched model rollouts (Janner et al. 2019).
struct RolloutParams {
  double per_real_step = 1.0;     // rollouts started per real step of the episode just played
  int length = 5;                 // steps per rollout (cut at a predicted failure)
  int retention_steps = 20000;    // the pool keeps rollouts of the last N real steps
  double max_share = 0.5;         // largest share of model data in a batch
  double error_good = 1e-4;       // held-out VE error at which the share is max_share
  double error_bad = 1e-2;        // ... and at which it is 0 (log-linear between)
  // Ensemble variants: a simulated episode or rollout ends before a step whose
  // members' disagreement (max over dims of their std, normalised delta units) exceeds this.
  double max_disagreement = 0.05;
};

// [budget] Updates per real step, independent of episode length.
struct BudgetParams {
  VariantSwitch per_real_step = VariantSwitch::by_variant;  // on: this rule instead of the per-episode one
  double updates_per_real_step = 2.0;
  int hold_episodes = 5;          // once the deployed actor held max_steps this many real episodes in a row
  double hold_fraction = 0.25;    // ... updates per real step are scaled by this
  double hold_lr_fraction = 1.0;  // ... and, any variant, actor and critic learning rates (1 = off)
  // ddpg-matched: the per-episode budget (updates_per_step, min, max) scaled
  // by this, the updates per real step of imb over DDPG in the committed sweep.
  double matched_factor = 1.5;
};

// [td3]
struct Td3Params {
  VariantSwitch enabled = VariantSwitch::by_variant;
  float target_noise = 0.2f;
  float target_noise_clip = 0.5f;
  int policy_delay = 2;
};

// [reward] Optional shaping on top of the plant's score (0 = off), for a
// plant whose task shapes (sim/plant_sim.hpp, kShapes; refused for others):
// r = score - theta_weight (theta / theta_limit)^2 - x_weight (x / x_limit)^2.
using RewardParams = plant::RewardShaping;

// [plant] Which registered plant (tools/plants/plant_registry.hpp) and its settings.
struct PlantSettings {
  std::string id;          // a registered plant_id
  double friction = 0.0;   // only for a plant with a friction parameter (kHasFriction)
  int max_steps = 2000;    // episode length limit (truncation, not a terminal state)
};

// [export] The LQR fallback's weights, in the plant's LQR coordinates
// (sim/<plant>.hpp, lqr_step): Q = diag(q), action cost r.
struct LqrSettings {
  std::vector<double> q;
  double r = 1.0;
};

// [eval] The end-of-run test of the exported blobs on the plant, noise-free.
struct FinalEvalParams {
  int episodes = 100;
  double pass_fraction = 1.0;     // share of episodes that must survive (the plant's definition)
  // Checkpoint tests during the run: every `every` real episodes (0: none),
  // best() and the learner as exported blobs, `episodes` noise-free episodes
  // each (checkpoints.csv). Only reads the trainer: the run is the same bits.
  int every = 0;
};

inline constexpr int kMaxThreads = 64;  // run.threads' bound

struct TrainConfig {
  TrainConfig();                                  // the default plant's defaults
  explicit TrainConfig(const std::string& plant);  // this plant's; throws std::invalid_argument if unknown
  // [run]
  std::string variant = "imb";
  std::int64_t seed = 10;
  int episodes = 500;  // real episodes
  double max_minutes = 0;        // 0 = no guard
  bool record_wall_time = true;  // false writes wall_s = cpu_s = 0 (bit-identical outputs)
  // run.threads: how many threads train (0 = automatic, WorkerPool::automatic_threads).
  // How fast, never what: every count gives the same bits, so it is not part of
  // the run's configuration and config.toml does not record it.
  int threads = 0;
  // [plant]
  PlantSettings plant;
  // [obs] fixed normalisation: n = s / scale (the plant's known ranges), one per channel
  std::vector<float> obs_scale;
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
  // Ensemble variants only (the others run one VE and hold nothing out):
  int ve_ensemble = 5;                // members
  double ve_validation_share = 0.1;   // share of real transitions held out of VE training
  // [sim]
  int sim_horizon = 200;              // simulated-episode length bound (VE validity)
  std::string sim_start = "buffer";   // buffer: start from a stored real state; reset: plant reset
  // [sr] (kind comes from the variant; error_gated from the variant or sr_error_gated)
  SrParams sr;
  VariantSwitch sr_error_gated = VariantSwitch::by_variant;
  // [seb]
  double seb_capacity_fraction = 0.15;  // of buffer_capacity
  double seb_max_batch_fraction = 0.25;
  // [pt]
  PtParams pt;
  // [gate] [rollout] [budget] [td3] [reward] [eval]
  GateParams gate;
  RolloutParams rollout;
  BudgetParams budget;
  Td3Params td3;
  RewardParams reward;
  FinalEvalParams final_eval;
  // [export]
  int bridge_horizon_steps = 50;
  LqrSettings lqr;
};

// Sets the keys whose default is the plant's (plant.id, plant.max_steps,
// obs.scale, ve.delta_scale, export.lqr_q/lqr_r, gate.arm_score, pt.threshold).
void apply_plant_defaults(TrainConfig& c, const std::string& plant);

// Applies one "section.key" = text value; throws std::invalid_argument with
// a clear message for an unknown key or a bad value.
void set_config_value(TrainConfig& c, const std::string& key, const std::string& value);
// Reads a TOML file into c (only the keys it contains); throws on errors.
void load_config_file(TrainConfig& c, const std::string& path);
// Full resolved configuration as TOML text (every key).
std::string config_to_toml(const TrainConfig& c);
// Checks ranges, the variant and what the export at the end of a run needs
// (the compiled network shapes); throws std::invalid_argument.
void validate_config(const TrainConfig& c);

// A configuration that passed validate_config, with its variant resolved
// (the SR kind and the PT switch set from it): made once where a run starts,
// then passed on read-only. Implicit, so a TrainConfig converts there.
class ResolvedConfig {
 public:
  ResolvedConfig(TrainConfig c);  // throws std::invalid_argument as validate_config
  const TrainConfig& config() const { return config_; }
  const Variant& variant() const { return variant_; }

 private:
  Variant variant_;
  TrainConfig config_;
};
std::vector<std::string> config_keys();

}  // namespace imb::train
