// The deployment gate (docs/trainer.md, "The deployment gate"): the learner's
// and the deployed actor's VE scores, the deploy decision after each real
// episode's updates, and the restore of the best validated actor on a collapse.
#include <algorithm>
#include <random>

#include "tools/train/trainer.hpp"

namespace imb::train {

namespace {
// restore_below x best for a score >= 0 (e.g. steps survived); for a
// negative one (a return of costs) as far below it: best x (2 - restore_below).
double restore_threshold(double best, double restore_below) {
  return best >= 0 ? restore_below * best : best * (2.0 - restore_below);
}
}  // namespace

// Mean score (step_score summed: sim/<plant>.hpp, e.g. the steps survived or
// the plant's return) of gate.episodes VE episodes of `actor` in
// ensemble member `member`, with the training noise, from the plant's reset
// distribution; the seed fixes starts and noise so that two actors are
// compared on the same episodes. A non-finite prediction ends the episode
// and scores as the plant's failure_score.
double Trainer::ve_score(const Mlp& actor, std::uint64_t seed, int member) const {
  const VirtualEnv& ve = ve_->member(member);
  std::mt19937_64 rng(seed);
  ExplorationNoise noise(cfg_.noise);
  const int horizon = cfg_.gate.horizon > 0 ? cfg_.gate.horizon : cfg_.plant.max_steps;
  float obs_n[kMaxObsDim];
  double total = 0;
  for (int e = 0; e < cfg_.gate.episodes; ++e) {
    Obs s = plant_->draw_start(rng);
    noise.reset();
    int steps = 0;
    double score = 0;
    while (steps < horizon) {
      normalise(s, obs_n);
      float a = 0;
      actor.forward_one(obs_n, &a);
      const double action = plant::clamp_action(a + noise.sample(rng));
      const Obs s2 = ve.predict(s, action);
      ++steps;
      if (!finite_state(s2, dim_)) {
        score += plant_->failure_score();
        break;
      }
      score += step_score(s, action, s2);
      if (plant_->failed(s2)) break;
      s = s2;
    }
    total += score;
  }
  return total / cfg_.gate.episodes;
}

// Scores the actor that just acted on the plant and keeps the best one.
// Unarmed (no gate, or no actor has reached gate.arm_score yet): the learner
// acts and an actor's score is its episode's score (EpisodeRecord::score). Armed: a deployed
// generation's score is min(its VE score, the mean of its real episodes), and
// a real episode below restore_below x the best score restores the best
// generation (actor, critics, targets) into learner and plant.
void Trainer::score_acting_actor(EpisodeRecord& rec) {
  if (!gate_armed_) {
    if (rec.score >= best_score_) {
      best_score_ = rec.score;
      best_.actor.assign(acting_.params(), acting_.params() + acting_.param_count());
      if (ve_) best_.ve.assign(ve()->net().params(), ve()->net().params() + ve()->net().param_count());
      best_weights_ = deployed_weights_;
    }
    if (variant_.gate && plant_->episode_measure(rec.steps, rec.score) >= cfg_.gate.arm_score) {
      // This actor becomes the first deployed generation; from now on only a
      // VE-validated learner replaces it.
      gate_armed_ = true;
      generation_ = best_generation_ = 1;
      deployed_ve_score_ = rec.score;
      gen_real_sum_ = rec.score;
      gen_real_count_ = 1;
      best_score_ = rec.score;
      best_weights_ = deployed_weights_;
      best_.actor = deployed_weights_.actor;
    }
    return;
  }
  gen_real_sum_ += rec.score;
  ++gen_real_count_;
  const double score = std::min(deployed_ve_score_, gen_real_sum_ / gen_real_count_);
  if (generation_ == best_generation_ || score >= best_score_) {
    best_score_ = score;
    best_generation_ = generation_;
    best_weights_ = deployed_weights_;
    best_.actor = deployed_weights_.actor;
    if (ve_) best_.ve.assign(ve()->net().params(), ve()->net().params() + ve()->net().param_count());
  }
  if (best_generation_ != generation_ && rec.score < restore_threshold(best_score_, cfg_.gate.restore_below)) {
    agent_.set_weights(best_weights_);
    deployed_weights_ = best_weights_;
    std::copy(best_weights_.actor.begin(), best_weights_.actor.end(), acting_.params());
    generation_ = best_generation_;
    gen_real_sum_ = best_score_;
    gen_real_count_ = 1;
    deployed_ve_score_ = best_score_;
    rec.restored_best = true;
    ++restores_;
  }
}

// After the updates: the learner replaces the deployed actor only if its VE
// score is at least the deployed actor's on the same episodes, in every
// ensemble member (each member plays both actors' episodes; the first member
// where the learner scores lower refuses it, and the rest are not played).
// The recorded scores are the minima over the members played.
void Trainer::gate_after_updates(EpisodeRecord& rec) {
  if (!gate_armed_) return;
  const std::uint64_t seed = gate_rng_();
  bool passed = true;
  for (int m = 0; m < ve_->size() && passed; ++m) {
    const double learner = ve_score(agent_.actor(), seed, m), deployed = ve_score(acting_, seed, m);
    rec.gate_learner = m == 0 ? learner : std::min(rec.gate_learner, learner);
    rec.gate_deployed = m == 0 ? deployed : std::min(rec.gate_deployed, deployed);
    passed = learner >= deployed;
  }
  if (!passed) return;
  acting_ = agent_.actor();
  deployed_weights_ = agent_.weights();
  deployed_ve_score_ = rec.gate_learner;
  ++generation_;
  gen_real_sum_ = 0;
  gen_real_count_ = 0;
  rec.deployed_learner = true;
}

}  // namespace imb::train
