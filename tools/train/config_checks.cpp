// What a configuration may hold: every value's range, checked before a run
// starts, and the variant's switches resolved into the one configuration a trainer runs.
#include <array>
#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "core/blob/blob_reader.hpp"
#include "tools/train/export_blob.hpp"
#include "tools/train/train_config.hpp"

namespace imb::train {

namespace {

// The exported fallback is the LQR of export.lqr_q, export.lqr_r: Q a
// diagonal >= 0 (positive semidefinite), r > 0, and the gains must exist and
// stabilise the linearised plant — found out here, not after a whole run.
void check_lqr(const TrainConfig& c) { (void)fallback_weights(c); }

// The keys sized or defined by the plant: one entry per channel, and the
// plant-specific keys refused for a plant without them.
void check_plant_keys(const TrainConfig& c, const PlantFacts& f) {
  const auto per_channel = [&](std::size_t n, const char* key) {
    if (n != static_cast<std::size_t>(f.dim()))
      throw std::invalid_argument(std::string(key) + " needs " + std::to_string(f.dim()) + " entries (one per channel of plant '" +
                                  f.id() + "'), not " + std::to_string(n));
  };
  per_channel(c.obs_scale.size(), "obs.scale");
  per_channel(c.ve.delta_scale.size(), "ve.delta_scale");
  if (!f.has_friction && c.plant.friction != 0)
    throw std::invalid_argument("plant.friction: plant '" + f.id() + "' has no friction parameter (leave it 0)");
  if (!f.shapes && (c.reward.theta_weight != 0 || c.reward.x_weight != 0))
    throw std::invalid_argument("reward.theta_weight, reward.x_weight: plant '" + f.id() +
                                "' takes no reward shaping (leave them 0)");
}

// Every check of validate_config but the variant's.
void check_values(const TrainConfig& c) {
  auto need = [](bool ok, const std::string& what) {
    if (!ok) throw std::invalid_argument(what);
  };
  need(c.seed >= 0 && c.seed <= kMaxSeed, "run.seed in 0.." + std::to_string(kMaxSeed));
  need(c.episodes >= 1, "run.episodes must be >= 1");
  need(c.max_minutes >= 0, "run.max_minutes must be >= 0");
  const PlantFacts facts = plant_facts(c);  // an unknown plant.id throws, naming the known ones
  check_plant_keys(c, facts);
  need(c.threads >= 0 && c.threads <= kMaxThreads,
       "run.threads must be 0 (automatic) .. " + std::to_string(kMaxThreads));
  need(c.plant.friction >= 0, "plant.friction must be >= 0");
  need(c.plant.max_steps >= 1, "plant.max_steps must be >= 1");
  for (float s : c.obs_scale) need(s > 0, "obs.scale entries must be > 0");
  for (float s : c.ve.delta_scale) need(s > 0, "ve.delta_scale entries must be > 0");
  need(c.ddpg.actor_lr > 0 && c.ddpg.critic_lr > 0 && c.ve.lr > 0, "learning rates must be > 0");
  need(c.ddpg.gamma > 0 && c.ddpg.gamma < 1, "ddpg.gamma must be in (0, 1)");
  need(c.ddpg.tau > 0 && c.ddpg.tau <= 1, "ddpg.tau must be in (0, 1]");
  need(c.batch >= 1 && c.ve_batch >= 1, "batch sizes must be >= 1");
  need(c.updates_per_step >= 0 && c.updates_per_step <= 100, "ddpg.updates_per_step in [0, 100]");
  need(c.min_updates_per_episode >= 0 && c.max_updates_per_episode >= c.min_updates_per_episode,
       "need 0 <= ddpg.min_updates_per_episode <= ddpg.max_updates_per_episode");
  need(c.learning_starts >= 1, "ddpg.learning_starts must be >= 1");
  need(c.warmup_steps >= 0, "ddpg.warmup_steps must be >= 0");
  need(c.buffer_capacity >= 1000, "ddpg.buffer_capacity must be >= 1000");
  need(c.noise.sigma >= 0, "noise.sigma must be >= 0");
  need(c.ve_train_steps >= 0 && c.ve_min_transitions >= 1, "ve.train_steps >= 0, ve.min_transitions >= 1");
  need(c.ve_ensemble >= 1 && c.ve_ensemble <= 16, "ve.ensemble in 1..16");
  need(c.ve_validation_share >= 0 && c.ve_validation_share <= 0.5, "ve.validation_share in [0, 0.5]");
  need(c.rollout.max_disagreement > 0, "rollout.max_disagreement must be > 0");
  need(c.sim_horizon >= 1, "sim.horizon must be >= 1");
  need(c.sim_start == "buffer" || c.sim_start == "reset", "sim.start must be buffer or reset");
  need(c.sr.constant >= 0 && c.sr.constant < 1, "sr.constant must be in [0, 1)");
  need(c.sr.psi >= 0 && c.sr.psi < 1, "sr.psi must be in [0, 1)");
  need(c.sr.eta > 0, "sr.eta must be > 0");
  need(c.seb_capacity_fraction > 0 && c.seb_capacity_fraction <= 1, "seb.capacity_fraction in (0, 1]");
  need(c.seb_max_batch_fraction >= 0 && c.seb_max_batch_fraction <= 1, "seb.max_batch_fraction in [0, 1]");
  need(c.pt.exit_consecutive >= 1 && c.pt.max_sim_episodes >= 1, "pt.exit_consecutive, pt.max_sim_episodes >= 1");
  // The blob reader's range (docs/blob-format.md), so a run cannot end in an export the reader refuses.
  need(c.bridge_horizon_steps >= 0 && c.bridge_horizon_steps <= imbrt::blob::kMaxBridgeHorizonSteps,
       "export.bridge_horizon_steps in 0..1000");
  check_lqr(c);
  need(c.gate.episodes >= 1 && c.gate.episodes <= 100, "gate.episodes in 1..100");
  need(c.gate.horizon >= 0, "gate.horizon must be >= 0 (0 = plant.max_steps)");
  need(std::isfinite(c.gate.arm_score), "gate.arm_score must be finite");
  need(c.gate.restore_below >= 0 && c.gate.restore_below <= 1, "gate.restore_below in [0, 1]");
  need(c.rollout.per_real_step >= 0 && c.rollout.per_real_step <= 100, "rollout.per_real_step in [0, 100]");
  need(c.rollout.length >= 1 && c.rollout.length <= 1000, "rollout.length in 1..1000");
  need(c.rollout.retention_steps >= 1, "rollout.retention_steps must be >= 1");
  need(c.rollout.max_share >= 0 && c.rollout.max_share < 1, "rollout.max_share in [0, 1)");
  need(c.rollout.error_good > 0 && c.rollout.error_bad > c.rollout.error_good,
       "need 0 < rollout.error_good < rollout.error_bad");
  need(c.budget.updates_per_real_step >= 0 && c.budget.updates_per_real_step <= 100,
       "budget.updates_per_real_step in [0, 100]");
  need(c.budget.matched_factor > 0 && c.budget.matched_factor <= 100, "budget.matched_factor in (0, 100]");
  need(c.budget.hold_episodes >= 1, "budget.hold_episodes must be >= 1");
  need(c.budget.hold_fraction >= 0 && c.budget.hold_fraction <= 1, "budget.hold_fraction in [0, 1]");
  need(c.budget.hold_lr_fraction > 0 && c.budget.hold_lr_fraction <= 1, "budget.hold_lr_fraction in (0, 1]");
  need(c.td3.target_noise >= 0 && c.td3.target_noise_clip >= 0, "td3.target_noise and td3.target_noise_clip >= 0");
  need(c.td3.policy_delay >= 1 && c.td3.policy_delay <= 100, "td3.policy_delay in 1..100");
  need(c.reward.theta_weight >= 0 && c.reward.x_weight >= 0, "reward weights must be >= 0");
  need(c.final_eval.episodes >= 0 && c.final_eval.episodes <= 100000, "eval.episodes in 0..100000");
  need(c.final_eval.pass_fraction >= 0 && c.final_eval.pass_fraction <= 1, "eval.pass_fraction in [0, 1]");
  need(c.final_eval.every >= 0, "eval.every >= 0");
  need(c.final_eval.every == 0 || c.final_eval.episodes > 0, "eval.every needs eval.episodes > 0");
}

}  // namespace

namespace {

std::string widths_text(const std::vector<int>& w) {
  std::string s = "[";
  for (std::size_t i = 0; i < w.size(); ++i) s += (i ? ", " : "") + std::to_string(w[i]);
  return s + "]";
}

// The export at the end of a run needs the shapes core is compiled for:
// refused here, not after the whole run (docs/trainer.md).
void check_exportable(const TrainConfig& c, const Variant& v) {
  const auto need_widths = [](const std::vector<int>& got, const std::vector<int>& want, const char* key) {
    if (got != want)
      throw std::invalid_argument(std::string(key) + " must be " + widths_text(want) + ", not " + widths_text(got) +
                                  ": the exported network must have the shape the plant's profile compiles "
                                  "(core/plants/<plant>/profile.hpp)");
  };
  need_widths(c.ddpg.actor_hidden, compiled_actor_hidden(c), "ddpg.actor_hidden");
  if (v.ve) need_widths(c.ve.hidden, compiled_ve_hidden(c), "ve.hidden");
}

}  // namespace

void validate_config(const TrainConfig& c) {
  const Variant v = variant_by_name(c.variant);
  check_values(c);
  check_exportable(c, v);
}

namespace {
bool switched(VariantSwitch s, bool by_variant) {
  return s == VariantSwitch::by_variant ? by_variant : s == VariantSwitch::on;
}
}  // namespace

ResolvedConfig::ResolvedConfig(TrainConfig c) : variant_(variant_by_name(c.variant)) {
  check_values(c);
  variant_.td3 = switched(c.td3.enabled, variant_.td3);
  variant_.per_real_step = switched(c.budget.per_real_step, variant_.per_real_step);
  c.sr.kind = variant_.sr;
  variant_.error_sr = switched(c.sr_error_gated, variant_.error_sr);
  c.sr.error_gated = variant_.error_sr;
  c.pt.enabled = variant_.pt;
  config_ = std::move(c);
}

}  // namespace imb::train
