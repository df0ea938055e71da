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

ObsNormaliser make_normaliser(const TrainConfig& c) {
  ObsNormaliser n;
  for (int k = 0; k < kObsDim; ++k) n.scale[k] = 1.0f / c.obs_scale[k];
  return n;
}

void fill(Transition& t, const plant::CartPoleState& s, double a, double r,
          const plant::CartPoleState& s2, bool terminal, bool simulated) {
  const double p[kObsDim] = {s.x, s.x_dot, s.theta, s.theta_dot};
  const double q[kObsDim] = {s2.x, s2.x_dot, s2.theta, s2.theta_dot};
  for (int k = 0; k < kObsDim; ++k) {
    t.obs[k] = static_cast<float>(p[k]);
    t.next_obs[k] = static_cast<float>(q[k]);
  }
  t.action = static_cast<float>(a);
  t.reward = static_cast<float>(r);
  t.terminal = terminal;
  t.simulated = simulated;
}

bool finite(const plant::CartPoleState& s) {
  return std::isfinite(s.x) && std::isfinite(s.x_dot) && std::isfinite(s.theta) &&
         std::isfinite(s.theta_dot);
}

}  // namespace

Trainer::Trainer(const TrainConfig& cfg)
    : cfg_(cfg),
      variant_(variant_by_name(cfg.variant)),
      norm_(make_normaliser(cfg)),
      init_rng_(stream(cfg.seed, 1)),
      env_rng_(stream(cfg.seed, 2)),
      noise_rng_(stream(cfg.seed, 3)),
      sample_rng_(stream(cfg.seed, 4)),
      kind_rng_(stream(cfg.seed, 5)),
      sim_rng_(stream(cfg.seed, 6)),
      plant_(cfg.plant),
      agent_(cfg.ddpg, init_rng_),
      real_buf_(static_cast<std::size_t>(cfg.buffer_capacity)),
      noise_(cfg.noise),
      pt_([&] {
        PtParams p = cfg.pt;
        p.enabled = variant_by_name(cfg.variant).pt;
        return p;
      }()) {
  validate_config(cfg_);
  cfg_.sr.kind = variant_.sr;
  if (variant_.ve) ve_ = std::make_unique<VirtualEnv>(cfg_.ve, norm_, init_rng_);
  if (variant_.seb) {
    const auto cap = static_cast<std::size_t>(
        std::max(1.0, std::round(cfg_.seb_capacity_fraction * cfg_.buffer_capacity)));
    seb_ = std::make_unique<ReplayBuffer>(cap);
  }
  batch_.resize(cfg_.batch);
  ve_batch_.resize(cfg_.ve_batch);
  best_ = snapshot();
  start_ = std::chrono::steady_clock::now();
}

void Trainer::normalise(const plant::CartPoleState& s, float* out) const {
  const double p[kObsDim] = {s.x, s.x_dot, s.theta, s.theta_dot};
  for (int k = 0; k < kObsDim; ++k)
    out[k] = (static_cast<float>(p[k]) - norm_.offset[k]) * norm_.scale[k];
}

double Trainer::policy(const plant::CartPoleState& s) const {
  float n[kObsDim];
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
  if (ve_) s.ve.assign(ve_->net().params(), ve_->net().params() + ve_->net().param_count());
  return s;
}

// SEB mixing rule: a batch takes n_sim = round(B * |SEB| / (|SEB| + |D|))
// simulated transitions (uniform over the union of both buffers), capped at
// seb.max_batch_fraction * B; the rest come from the real buffer D.
void Trainer::train_agent(int steps) {
  if (static_cast<int>(real_buf_.size()) < cfg_.learning_starts) return;
  const int n = std::clamp(static_cast<int>(std::lround(cfg_.updates_per_step * steps)),
                           cfg_.min_updates_per_episode, cfg_.max_updates_per_episode);
  const int b = cfg_.batch;
  int n_sim = 0;
  if (seb_ && seb_->size() > 0) {
    const double frac = static_cast<double>(seb_->size()) /
                        static_cast<double>(seb_->size() + real_buf_.size());
    n_sim = static_cast<int>(std::lround(b * std::min(frac, cfg_.seb_max_batch_fraction)));
  }
  for (int u = 0; u < n; ++u) {
    batch_.simulated = 0;
    sample_into(real_buf_, norm_, sample_rng_, 0, b - n_sim, batch_);
    if (n_sim > 0) sample_into(*seb_, norm_, sample_rng_, b - n_sim, n_sim, batch_);
    agent_.update(batch_);
    agent_simulated_samples_ += batch_.simulated;
    ++updates_;
  }
}

// The VE learns from the real buffer D only; without a SEB, D also holds the
// simulated transitions (the paper's bootstrapping problem, section 3-3).
double Trainer::train_ve() {
  if (!ve_ || static_cast<int>(real_buf_.size()) < cfg_.ve_batch) return last_ve_loss_;
  double loss = 0;
  for (int i = 0; i < cfg_.ve_train_steps; ++i) {
    ve_batch_.simulated = 0;
    sample_into(real_buf_, norm_, sample_rng_, 0, cfg_.ve_batch, ve_batch_);
    loss = ve_->train_step(ve_batch_);
  }
  if (cfg_.ve_train_steps > 0) last_ve_loss_ = loss;
  return last_ve_loss_;
}

plant::CartPoleState Trainer::sim_start_state() {
  if (cfg_.sim_start == "buffer" && real_buf_.size() > 0) {
    std::uniform_int_distribution<std::size_t> pick(0, real_buf_.size() - 1);
    for (int tries = 0; tries < 32; ++tries) {
      const std::size_t i = pick(sim_rng_);
      if (real_buf_.simulated(i)) continue;  // start only from states the plant visited
      const float* s = real_buf_.obs(i);
      return {s[0], s[1], s[2], s[3]};
    }
  }
  std::uniform_real_distribution<double> u(-cfg_.plant.reset_range, cfg_.plant.reset_range);
  plant::CartPoleState s;
  s.x = u(sim_rng_);
  s.x_dot = u(sim_rng_);
  s.theta = u(sim_rng_);
  s.theta_dot = u(sim_rng_);
  return s;
}

EpisodeRecord Trainer::play_episode(bool real) {
  EpisodeRecord rec;
  rec.real = real;
  noise_.reset();
  Transition t{};
  float obs_n[kObsDim];
  std::uniform_real_distribution<double> uniform_action(-1.0, 1.0);
  if (real) {
    plant::CartPoleState s = plant_.reset(env_rng_);
    for (;;) {
      normalise(s, obs_n);
      double a = real_steps_ < cfg_.warmup_steps
                     ? uniform_action(noise_rng_)
                     : agent_.act(obs_n) + noise_.sample(noise_rng_);
      a = plant::clamp_action(a);
      const auto r = plant_.step(a);
      const plant::CartPoleState s2 = plant_.state();
      fill(t, s, a, r.reward * cfg_.reward_scale, s2, r.terminated, false);
      real_buf_.add(t);
      ++rec.steps;
      ++real_steps_;
      rec.reward += r.reward;
      s = s2;
      if (r.terminated || r.truncated) break;
    }
    ++real_episodes_;
    last40_.push_back(rec.steps);
    if (last40_.size() > 40) last40_.pop_front();
    rec.ve_loss = train_ve();
    train_agent(rec.steps);
    pt_.on_real_episode(avg40());
  } else {
    plant::CartPoleState s = sim_start_state();
    ReplayBuffer& dest = seb_ ? *seb_ : real_buf_;
    bool failed = false;
    for (int k = 0; k < cfg_.sim_horizon; ++k) {
      normalise(s, obs_n);
      const double a = plant::clamp_action(agent_.act(obs_n) + noise_.sample(noise_rng_));
      const plant::CartPoleState s2 = ve_->predict(s, a);
      // Reward and termination from the predicted state, by the plant's rules.
      failed = !finite(s2) || plant::cartpole_out_of_bounds(cfg_.plant, s2);
      if (!finite(s2)) break;
      fill(t, s, a, 1.0 * cfg_.reward_scale, s2, failed, true);
      dest.add(t);
      ++rec.steps;
      ++sim_steps_;
      rec.reward += 1.0;
      s = s2;
      if (failed) break;
    }
    ++sim_episodes_;
    rec.reached_horizon = !failed && rec.steps == cfg_.sim_horizon;
    rec.ve_loss = last_ve_loss_;
    train_agent(rec.steps);
    pt_.on_sim_episode(rec.reached_horizon);
  }
  ++episodes_;
  rec.episode = episodes_;
  rec.real_index = real_episodes_;
  rec.avg40_real = avg40();
  rec.pt_mode = pt_.mode();
  rec.real_steps_total = real_steps_;
  if (real && rec.avg40_real > best_avg40_) {
    best_avg40_ = rec.avg40_real;
    best_ = snapshot();
  }
  return rec;
}

bool Trainer::next_is_simulated() {
  if (!ve_ || static_cast<int>(real_buf_.size()) < cfg_.ve_min_transitions) return false;
  if (pt_.mode() == PtMode::ve_training) return true;
  std::uniform_real_distribution<double> u(0.0, 1.0);
  return u(kind_rng_) < simulation_rate(cfg_.sr, real_episodes_);
}

void Trainer::run(const std::function<void(const EpisodeRecord&)>& on_episode) {
  start_ = std::chrono::steady_clock::now();
  while (real_episodes_ < cfg_.episodes) {
    const double sr = ve_ ? simulation_rate(cfg_.sr, real_episodes_) : 0.0;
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
