#include "tools/train/trainer.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

namespace imb::train {

namespace {

std::mt19937_64 stream(std::int64_t seed, std::uint32_t id) {
  std::seed_seq seq{static_cast<std::uint32_t>(seed), static_cast<std::uint32_t>(seed >> 32), id};
  return std::mt19937_64(seq);
}

ObsNormaliser make_normaliser(const TrainConfig& c, int dim) {
  ObsNormaliser n(dim);
  for (int k = 0; k < dim; ++k) n.scale[static_cast<std::size_t>(k)] = 1.0f / c.obs_scale[static_cast<std::size_t>(k)];
  return n;
}

void fill(Transition& t, int dim, const Obs& s, double a, double r, const Obs& s2, bool terminal, bool simulated) {
  for (std::size_t k = 0; k < static_cast<std::size_t>(dim); ++k) {
    t.obs[k] = static_cast<float>(s[k]);
    t.next_obs[k] = static_cast<float>(s2[k]);
  }
  t.action = static_cast<float>(a);
  t.reward = static_cast<float>(r);
  t.terminal = terminal;
  t.simulated = simulated;
}

Obs stored_obs(const float* s, int dim) {
  Obs o{};
  for (std::size_t k = 0; k < static_cast<std::size_t>(dim); ++k) o[k] = s[k];
  return o;
}

// The held-out split keeps the most recent this many validation transitions:
// at a 0.1 share that is the last ~25 2000-step episodes, and evaluating K
// members on them after each real episode stays cheap.
constexpr std::size_t kValidationKept = 5000;

std::unique_ptr<VeEnsemble> make_ensemble(const TrainConfig& c, int members, const ObsNormaliser& norm,
                                          std::mt19937_64& init_rng) {
  std::vector<std::mt19937_64> init, batch;
  for (int m = 1; m < members; ++m) {
    init.push_back(stream(c.seed, 100 + static_cast<std::uint32_t>(m)));
    batch.push_back(stream(c.seed, 200 + static_cast<std::uint32_t>(m)));
  }
  return std::make_unique<VeEnsemble>(c.ve, norm, init_rng, std::move(init), std::move(batch));
}

// The VE's newest error on data it has not trained on: the held-out split's
// when the run keeps one, else the episode just played, before training on it.
double newest_ve_error(const EpisodeRecord& rec) {
  return std::isfinite(rec.ve_val_error) ? rec.ve_val_error : rec.ve_heldout;
}

DdpgParams agent_params(const TrainConfig& c, const Variant& v) {
  DdpgParams p = c.ddpg;
  if (v.td3) {
    p.twin_critics = true;
    p.target_noise = c.td3.target_noise;
    p.target_noise_clip = c.td3.target_noise_clip;
    p.policy_delay = c.td3.policy_delay;
  }
  return p;
}

}  // namespace

Trainer::Trainer(const ResolvedConfig& resolved)
    : cfg_(resolved.config()),
      variant_(resolved.variant()),
      plant_(make_train_plant(cfg_)),
      dim_(plant_->dim()),
      norm_(make_normaliser(cfg_, dim_)),
      init_rng_(stream(cfg_.seed, 1)),
      env_rng_(stream(cfg_.seed, 2)),
      noise_rng_(stream(cfg_.seed, 3)),
      sample_rng_(stream(cfg_.seed, 4)),
      kind_rng_(stream(cfg_.seed, 5)),
      sim_rng_(stream(cfg_.seed, 6)),
      agent_(agent_params(cfg_, variant_), dim_, init_rng_),
      real_buf_(static_cast<std::size_t>(cfg_.buffer_capacity), dim_),
      noise_(cfg_.noise),
      pt_(cfg_.pt),
      rollout_rng_(stream(cfg_.seed, 7)),
      gate_rng_(stream(cfg_.seed, 8)),
      acting_(agent_.actor()) {
  if (variant_.ve) ve_ = make_ensemble(cfg_, variant_.ensemble ? cfg_.ve_ensemble : 1, norm_, init_rng_);
  member_rng_ = stream(cfg_.seed, 9);
  if (variant_.ensemble && cfg_.ve_validation_share > 0) {
    validation_share_ = cfg_.ve_validation_share;
    validation_ = std::make_unique<ReplayBuffer>(kValidationKept, dim_);
  }
  if (variant_.seb) {
    const auto cap = static_cast<std::size_t>(
        std::max(1.0, std::round(cfg_.seb_capacity_fraction * cfg_.buffer_capacity)));
    seb_ = std::make_unique<ReplayBuffer>(cap, dim_);
  }
  if (variant_.rollouts) {
    const double cap = cfg_.rollout.retention_steps * cfg_.rollout.per_real_step * cfg_.rollout.length;
    pool_ = std::make_unique<ReplayBuffer>(static_cast<std::size_t>(std::max(1.0, std::round(cap))), dim_);
  }
  batch_.resize(cfg_.batch, dim_);
  best_ = snapshot();
  deployed_weights_ = agent_.weights();
  best_weights_ = deployed_weights_;
  start_ = std::chrono::steady_clock::now();
  workers_ = std::make_unique<WorkerPool>(cfg_.threads > 0 ? cfg_.threads : WorkerPool::automatic_threads());
  agent_.set_pool(workers_.get());
  if (ve_) ve_->set_pool(workers_.get());
}

void Trainer::normalise(const Obs& s, float* out) const {
  for (std::size_t k = 0; k < static_cast<std::size_t>(dim_); ++k)
    out[k] = (static_cast<float>(s[k]) - norm_.offset[k]) * norm_.scale[k];
}

double Trainer::policy(const Obs& s) const {
  float n[kMaxObsDim];
  normalise(s, n);
  return agent_.act(n);
}

double Trainer::avg40() const {
  if (last40_.empty()) return 0.0;
  return std::accumulate(last40_.begin(), last40_.end(), 0.0) / static_cast<double>(last40_.size());
}

Snapshot Trainer::snapshot() const {
  Snapshot s;
  s.actor.assign(agent_.actor().params(), agent_.actor().params() + agent_.actor().param_count());
  if (ve_) s.ve.assign(ve()->net().params(), ve()->net().params() + ve()->net().param_count());
  return s;
}

// The per-step reward before reward_scale: the plant's score with the run's
// shaping (sim/<plant>.hpp: score).
double Trainer::step_score(const Obs& s, double a, const Obs& s2) const { return plant_->score(s, a, s2); }

double Trainer::reward_of(const Obs& s, double a, const Obs& s2) const {
  return step_score(s, a, s2) * cfg_.reward_scale;
}

int Trainer::update_budget(int steps, bool real) const {
  if (!variant_.per_real_step) {
    const double f = variant_.matched ? cfg_.budget.matched_factor : 1.0;
    // Clamped as doubles, then converted: a product beyond int's range is
    // the cap, not an overflow (lround's result cast to int would wrap).
    return static_cast<int>(std::clamp(std::round(f * cfg_.updates_per_step * steps),
                                       std::round(f * cfg_.min_updates_per_episode),
                                       std::round(f * cfg_.max_updates_per_episode)));
  }
  if (!real) return 0;
  double u = cfg_.budget.updates_per_real_step;
  if (holding()) u *= cfg_.budget.hold_fraction;
  return static_cast<int>(std::lround(u * steps));
}

// Batch mixing: with a SEB, n_sim = round(B * |SEB| / (|SEB| + |D|)) capped at
// seb.max_batch_fraction * B (uniform over the union of both buffers); with a
// rollout pool, n_sim = round(B * model_share). The rest come from D.
void Trainer::train_agent(int updates) {
  if (static_cast<int>(real_buf_.size()) < cfg_.learning_starts) return;
  const int b = cfg_.batch;
  int n_sim = 0;
  const ReplayBuffer* sim = seb_ ? seb_.get() : pool_.get();
  if (seb_ && seb_->size() > 0) {
    const double frac = static_cast<double>(seb_->size()) /
                        static_cast<double>(seb_->size() + real_buf_.size());
    n_sim = static_cast<int>(std::lround(b * std::min(frac, cfg_.seb_max_batch_fraction)));
  } else if (pool_ && pool_->size() > 0) {
    n_sim = static_cast<int>(std::lround(b * model_share_));
  }
  for (int u = 0; u < updates; ++u) {
    batch_.simulated = 0;
    sample_into(real_buf_, norm_, sample_rng_, 0, b - n_sim, batch_, workers_.get());
    if (n_sim > 0) sample_into(*sim, norm_, sample_rng_, b - n_sim, n_sim, batch_, workers_.get());
    agent_.update(batch_);
    agent_simulated_samples_ += batch_.simulated;
    ++updates_;
  }
}

// The VE learns from the real buffer D only (never its held-out split);
// without a SEB, D also holds the simulated transitions (the paper's
// bootstrapping problem, section 3-3). Every member trains on its own draws.
double Trainer::train_ve() {
  if (!ve_ || static_cast<int>(real_buf_.size() - real_buf_.validation_size()) < cfg_.ve_batch)
    return last_ve_loss_;
  const double loss = ve_->train(real_buf_, norm_, sample_rng_, cfg_.ve_batch, cfg_.ve_train_steps);
  if (cfg_.ve_train_steps > 0) last_ve_loss_ = loss;
  return last_ve_loss_;
}

bool Trainer::held_out(std::int64_t real_step) const { return held_out_step(real_step, validation_share_); }

// Each member's error on the held-out split, after this episode's VE training.
void Trainer::validate_ve(EpisodeRecord& rec) {
  if (!validation_ || validation_->size() == 0) return;
  Batch b;
  recent_into(*validation_, norm_, static_cast<int>(validation_->size()), b);
  rec.ve_val_members = ve_->validation_errors(b);
  double sum = 0;
  for (double e : rec.ve_val_members) sum += e;
  rec.ve_val_error = sum / static_cast<double>(rec.ve_val_members.size());
}

std::optional<VeCalibration> Trainer::ve_calibration() {
  if (!validation_ || validation_->size() == 0) return std::nullopt;
  Batch b;
  recent_into(*validation_, norm_, static_cast<int>(validation_->size()), b);
  return ve_->calibrate(b);
}

Obs Trainer::sim_start_state() {
  if (cfg_.sim_start == "buffer" && real_buf_.size() > 0) {
    std::uniform_int_distribution<std::size_t> pick(0, real_buf_.size() - 1);
    for (int tries = 0; tries < 32; ++tries) {
      const std::size_t i = pick(sim_rng_);
      if (real_buf_.simulated(i)) continue;  // start only from states the plant visited
      return stored_obs(real_buf_.obs(i), dim_);
    }
  }
  return plant_->draw_start(sim_rng_);
}

// Model rollouts branched from real states (MBPO): round(per_real_step x
// steps) rollouts of up to rollout.length steps with the learner and the
// training noise, into the pool; the VE never trains on the pool.
void Trainer::branch_rollouts(int real_steps) {
  if (!pool_ || static_cast<int>(real_buf_.size()) < cfg_.ve_min_transitions) return;
  const int n = static_cast<int>(std::lround(cfg_.rollout.per_real_step * real_steps));
  std::uniform_int_distribution<std::size_t> pick(0, real_buf_.size() - 1);
  ExplorationNoise noise(cfg_.noise);
  Transition t{};
  float obs_n[kMaxObsDim];
  const auto act = [&](const Obs& x) {
    normalise(x, obs_n);
    return plant::clamp_action(agent_.act(obs_n) + noise.sample(rollout_rng_));
  };
  const auto store = [&](const Obs& x, double a, const Obs& x2, bool failed) {
    fill(t, dim_, x, a, reward_of(x, a, x2), x2, failed, true);
    pool_->add(t);
    ++sim_steps_;
  };
  for (int i = 0; i < n; ++i) {
    const Obs start = stored_obs(real_buf_.obs(pick(rollout_rng_)), dim_);
    noise.reset();
    const RolloutEnd end = roll_out(*ve_, *plant_, start, cfg_.rollout.length,
                                    cfg_.rollout.max_disagreement, member_rng_, act, store);
    disagreement_cuts_ += end.cut ? 1 : 0;
  }
}

// ve_score, score_acting_actor, gate_after_updates: trainer_gate.cpp.

EpisodeRecord Trainer::play_real_episode() {
  EpisodeRecord rec;
  rec.real = true;
  rec.deployed_generation = generation_;
  if (!gate_armed_) {  // the learner acts; keep what acted
    acting_ = agent_.actor();
    if (variant_.gate) deployed_weights_ = agent_.weights();
  }
  noise_.reset();
  Transition t{};
  float obs_n[kMaxObsDim];
  std::uniform_real_distribution<double> uniform_action(-1.0, 1.0);
  Obs s = plant_->reset(env_rng_);
  Obs s2{};
  for (;;) {
    normalise(s, obs_n);
    float mu = 0;
    acting_.forward_one(obs_n, &mu);
    double a = real_steps_ < cfg_.warmup_steps ? uniform_action(noise_rng_) : mu + noise_.sample(noise_rng_);
    a = plant::clamp_action(a);
    const auto r = plant_->step(a, s2);
    fill(t, dim_, s, a, reward_of(s, a, s2), s2, r.terminated, false);
    t.validation = held_out(real_steps_);
    real_buf_.add(t);
    if (t.validation) validation_->add(t);
    ++rec.steps;
    ++real_steps_;
    rec.reward += r.reward;
    rec.score += step_score(s, a, s2);
    s = s2;
    if (r.terminated || r.truncated) break;
  }
  ++real_episodes_;
  rec.survived = plant_->survived();
  last40_.push_back(plant_->episode_measure(rec.steps, rec.score));
  if (last40_.size() > 40) last40_.pop_front();
  held_streak_ = rec.survived ? held_streak_ + 1 : 0;
  agent_.set_lr_scale(holding() ? static_cast<float>(cfg_.budget.hold_lr_fraction) : 1.0f);
  score_acting_actor(rec);
  if (ve_ && static_cast<int>(real_buf_.size()) >= cfg_.ve_batch + rec.steps) {
    Batch heldout;
    recent_into(real_buf_, norm_, rec.steps, heldout);  // not trained on yet
    const std::vector<double> errors = ve_->validation_errors(heldout);
    double sum = 0;
    for (double e : errors) sum += e;
    rec.ve_heldout = sum / static_cast<double>(errors.size());
  }
  rec.ve_loss = train_ve();
  validate_ve(rec);
  // An episode without a fresh error keeps the last level (and so the model share).
  if (const double e = newest_ve_error(rec); std::isfinite(e))
    ve_error_level_ = error_level(e, cfg_.rollout.error_good, cfg_.rollout.error_bad);
  if (pool_) model_share_ = cfg_.rollout.max_share * ve_error_level_;
  rec.model_share = model_share_;
  if (model_share_ > 0) branch_rollouts(rec.steps);
  rec.updates = update_budget(rec.steps, true);
  train_agent(rec.updates);
  gate_after_updates(rec);
  pt_.on_real_episode(avg40());
  return rec;
}

EpisodeRecord Trainer::play_sim_episode() {
  EpisodeRecord rec;
  rec.real = false;
  noise_.reset();
  Transition t{};
  float obs_n[kMaxObsDim];
  ReplayBuffer& dest = seb_ ? *seb_ : real_buf_;
  const auto act = [&](const Obs& x) {
    normalise(x, obs_n);
    return plant::clamp_action(agent_.act(obs_n) + noise_.sample(noise_rng_));
  };
  // Reward and termination from the predicted state, by the plant's rules.
  const auto store = [&](const Obs& x, double a, const Obs& x2, bool failed) {
    const double score = step_score(x, a, x2);
    fill(t, dim_, x, a, score * cfg_.reward_scale, x2, failed, true);
    dest.add(t);
    ++rec.steps;
    ++sim_steps_;
    rec.reward += plant_->reward(x, a, x2);
  };
  const RolloutEnd end =
      roll_out(*ve_, *plant_, sim_start_state(), cfg_.sim_horizon, cfg_.rollout.max_disagreement, member_rng_, act, store);
  disagreement_cuts_ += end.cut ? 1 : 0;  // beyond what the data support: a truncation
  ++sim_episodes_;
  rec.reached_horizon = !end.failed && rec.steps == cfg_.sim_horizon;
  rec.ve_loss = last_ve_loss_;
  rec.updates = update_budget(rec.steps, false);
  train_agent(rec.updates);
  pt_.on_sim_episode(rec.reached_horizon);
  return rec;
}

EpisodeRecord Trainer::play_episode(bool real) {
  EpisodeRecord rec = real ? play_real_episode() : play_sim_episode();
  ++episodes_;
  rec.episode = episodes_;
  rec.real_index = real_episodes_;
  rec.avg40_real = avg40();
  rec.pt_mode = pt_.mode();
  rec.real_steps_total = real_steps_;
  if (real && rec.avg40_real > best_avg40_) best_avg40_ = rec.avg40_real;
  return rec;
}

bool Trainer::next_is_simulated() {
  if (!ve_ || static_cast<int>(real_buf_.size()) < cfg_.ve_min_transitions) return false;
  if (pt_.mode() == PtMode::ve_training) return true;
  if (variant_.sr == SrKind::none) return false;
  std::uniform_real_distribution<double> u(0.0, 1.0);
  return u(kind_rng_) < simulation_rate(cfg_.sr, real_episodes_, ve_error_level_);
}

void Trainer::run(const std::function<void(const EpisodeRecord&)>& on_episode) {
  start_ = std::chrono::steady_clock::now();
  while (real_episodes_ < cfg_.episodes) {
    const double sr = ve_ ? simulation_rate(cfg_.sr, real_episodes_, ve_error_level_) : 0.0;
    const bool sim = episodes_ > 0 && next_is_simulated();
    EpisodeRecord rec = play_episode(!sim);
    rec.sr = sr;
    const double wall =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
    rec.wall_s = cfg_.record_wall_time ? wall : 0.0;
    if (on_episode) on_episode(rec);
    if (cfg_.max_minutes > 0 && wall > cfg_.max_minutes * 60.0) {
      stopped_by_time_ = true;
      break;
    }
  }
}

}  // namespace imb::train
