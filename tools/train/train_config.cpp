#include "tools/train/train_config.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <limits>
#include <type_traits>
#include <sstream>
#include <stdexcept>
#include <toml++/toml.h>

#include "core/blob/blob_reader.hpp"
#include "tools/common/toml_file.hpp"

namespace imb::train {

namespace {
std::vector<Variant> all_variants() {
  // name, ve, sr, seb, pt, gate, rollouts, td3, per_real_step, matched
  return {
      {"ddpg", false, SrKind::none, false, false},
      {"mb-const", true, SrKind::constant, false, false},
      {"mb-var", true, SrKind::variable, false, false},
      {"mb-var-seb", true, SrKind::variable, true, false},
      {"imb", true, SrKind::variable, true, true},
      {"imb-gated", true, SrKind::variable, true, true, true},
      {"ddpg-gated", true, SrKind::none, false, false, true},
      {"ddpg-matched", false, SrKind::none, false, false, false, false, false, false, true},
      {"gated-mbpo", true, SrKind::none, false, false, true, true, true, true},
      {"gated-mbpo-nogate", true, SrKind::none, false, false, false, true, true, true},
      {"gated-mbpo-norollout", true, SrKind::none, false, false, true, false, true, true},
      {"gated-mbpo-notd3", true, SrKind::none, false, false, true, true, false, true},
  };
}
}  // namespace

const std::vector<std::string>& variant_names() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> n;
    for (const auto& v : all_variants()) n.push_back(v.name);
    return n;
  }();
  return names;
}

Variant variant_by_name(const std::string& name) {
  for (const auto& v : all_variants())
    if (v.name == name) return v;
  std::string list;
  for (const auto& n : variant_names()) list += (list.empty() ? "" : ", ") + n;
  throw std::invalid_argument("unknown variant '" + name + "' (expected one of " + list + ")");
}

namespace {

[[noreturn]] void bad(const std::string& key, const std::string& v, const char* what) {
  throw std::invalid_argument("bad value '" + v + "' for " + key + ": expected " + what);
}

std::string trim(std::string s) {
  const auto b = s.find_first_not_of(" \t\"'");
  const auto e = s.find_last_not_of(" \t\"'");
  return b == std::string::npos ? std::string() : s.substr(b, e - b + 1);
}

std::int64_t parse_i64(const std::string& key, const std::string& v) {
  const std::string t = trim(v);
  try {
    std::size_t used = 0;
    const long long x = std::stoll(t, &used);
    if (used == t.size()) return x;
  } catch (const std::exception&) {
  }
  bad(key, v, "an integer");
}

double parse_f64(const std::string& key, const std::string& v) {
  const std::string t = trim(v);
  try {
    std::size_t used = 0;
    const double x = std::stod(t, &used);
    if (used == t.size() && std::isfinite(x)) return x;
  } catch (const std::exception&) {
  }
  bad(key, v, "a finite number");
}

bool parse_bool(const std::string& key, const std::string& v) {
  const std::string t = trim(v);
  if (t == "true" || t == "1") return true;
  if (t == "false" || t == "0") return false;
  bad(key, v, "true or false");
}

std::vector<std::string> split_list(const std::string& v) {
  std::string t = trim(v);
  if (!t.empty() && t.front() == '[') t.erase(0, 1);
  if (!t.empty() && t.back() == ']') t.pop_back();
  std::vector<std::string> out;
  std::stringstream ss(t);
  std::string item;
  while (std::getline(ss, item, ',')) {
    if (!trim(item).empty()) out.push_back(trim(item));
  }
  return out;
}

// Shortest text that reads back to the same value (readable config files).
template <class T>
std::string shortest(T x, int from, int to) {
  char buf[40];
  for (int p = from; p <= to; ++p) {
    std::snprintf(buf, sizeof buf, "%.*g", p, static_cast<double>(x));
    if (static_cast<T>(std::strtod(buf, nullptr)) == x) break;
  }
  std::string s = buf;
  if (s.find_first_of(".eEn") == std::string::npos) s += ".0";  // keep it a TOML float
  return s;
}
std::string fmt(double x) { return shortest(x, 6, 17); }
std::string fmt(float x) { return shortest(x, 6, 9); }

struct Field {
  std::string key;
  std::function<void(TrainConfig&, const std::string&)> set;
  std::function<std::string(const TrainConfig&)> get;
};

template <class T, class Acc>
Field number(std::string key, Acc acc) {
  Field f;
  f.key = key;
  f.set = [key, acc](TrainConfig& c, const std::string& v) {
    if constexpr (std::is_same_v<T, bool>) {
      acc(c) = parse_bool(key, v);
    } else if constexpr (std::is_integral_v<T>) {
      const std::int64_t x = parse_i64(key, v);
      if (x < static_cast<std::int64_t>(std::numeric_limits<T>::min()) ||
          x > static_cast<std::int64_t>(std::numeric_limits<T>::max()))
        bad(key, v, "an integer in range");
      acc(c) = static_cast<T>(x);
    } else {
      acc(c) = static_cast<T>(parse_f64(key, v));
    }
  };
  f.get = [acc](const TrainConfig& c) -> std::string {
    const T x = acc(const_cast<TrainConfig&>(c));
    if constexpr (std::is_same_v<T, bool>) return x ? "true" : "false";
    else if constexpr (std::is_integral_v<T>) return std::to_string(x);
    else return fmt(x);
  };
  return f;
}

template <class Acc>
Field text(std::string key, Acc acc) {
  return {key, [acc](TrainConfig& c, const std::string& v) { acc(c) = trim(v); },
          [acc](const TrainConfig& c) { return "\"" + acc(const_cast<TrainConfig&>(c)) + "\""; }};
}

// Fixed-length float array (T* accessor) or a variable int list.
template <class T, int N, class Acc>
Field array(std::string key, Acc acc) {
  Field f;
  f.key = key;
  f.set = [key, acc](TrainConfig& c, const std::string& v) {
    const auto items = split_list(v);
    if (static_cast<int>(items.size()) != N) bad(key, v, "a list of 4 numbers");
    for (int i = 0; i < N; ++i) acc(c)[i] = static_cast<T>(parse_f64(key, items[i]));
  };
  f.get = [acc](const TrainConfig& c) {
    std::string s = "[";
    for (int i = 0; i < N; ++i) s += (i ? ", " : "") + fmt(acc(const_cast<TrainConfig&>(c))[i]);
    return s + "]";
  };
  return f;
}

template <class Acc>
Field int_list(std::string key, Acc acc) {
  Field f;
  f.key = key;
  f.set = [key, acc](TrainConfig& c, const std::string& v) {
    std::vector<int> out;
    for (const auto& it : split_list(v)) {
      const auto x = parse_i64(key, it);
      if (x < 1 || x > 256) bad(key, v, "a list of layer widths in 1..256");
      out.push_back(static_cast<int>(x));
    }
    if (out.empty()) bad(key, v, "at least one hidden layer");
    acc(c) = out;
  };
  f.get = [acc](const TrainConfig& c) {
    std::string s = "[";
    const auto& v = acc(const_cast<TrainConfig&>(c));
    for (std::size_t i = 0; i < v.size(); ++i) s += (i ? ", " : "") + std::to_string(v[i]);
    return s + "]";
  };
  return f;
}

#define ACC(expr) [](TrainConfig & c) -> auto& { return expr; }

const std::vector<Field>& fields() {
  static const std::vector<Field> f = {
      text("run.variant", ACC(c.variant)),
      number<std::int64_t>("run.seed", ACC(c.seed)),
      number<int>("run.episodes", ACC(c.episodes)),
      number<double>("run.max_minutes", ACC(c.max_minutes)),
      number<bool>("run.record_wall_time", ACC(c.record_wall_time)),
      number<double>("plant.friction", ACC(c.plant.friction)),
      number<int>("plant.max_steps", ACC(c.plant.max_steps)),
      array<float, 4>("obs.scale", [](TrainConfig& c) { return c.obs_scale; }),
      int_list("ddpg.actor_hidden", ACC(c.ddpg.actor_hidden)),
      int_list("ddpg.critic_hidden", ACC(c.ddpg.critic_hidden)),
      number<float>("ddpg.actor_lr", ACC(c.ddpg.actor_lr)),
      number<float>("ddpg.critic_lr", ACC(c.ddpg.critic_lr)),
      number<float>("ddpg.gamma", ACC(c.ddpg.gamma)),
      number<float>("ddpg.tau", ACC(c.ddpg.tau)),
      number<float>("ddpg.final_init", ACC(c.ddpg.final_init)),
      number<int>("ddpg.batch", ACC(c.batch)),
      number<double>("ddpg.updates_per_step", ACC(c.updates_per_step)),
      number<int>("ddpg.min_updates_per_episode", ACC(c.min_updates_per_episode)),
      number<int>("ddpg.max_updates_per_episode", ACC(c.max_updates_per_episode)),
      number<int>("ddpg.learning_starts", ACC(c.learning_starts)),
      number<int>("ddpg.warmup_steps", ACC(c.warmup_steps)),
      number<int>("ddpg.buffer_capacity", ACC(c.buffer_capacity)),
      number<float>("ddpg.reward_scale", ACC(c.reward_scale)),
      Field{"noise.kind",
            [](TrainConfig& c, const std::string& v) { c.noise.kind = parse_noise_kind(trim(v)); },
            [](const TrainConfig& c) {
              return std::string(c.noise.kind == NoiseKind::none       ? "\"none\""
                                 : c.noise.kind == NoiseKind::gaussian ? "\"gaussian\""
                                                                       : "\"ou\"");
            }},
      number<double>("noise.sigma", ACC(c.noise.sigma)),
      number<double>("noise.ou_theta", ACC(c.noise.ou_theta)),
      number<double>("noise.ou_dt", ACC(c.noise.ou_dt)),
      int_list("ve.hidden", ACC(c.ve.hidden)),
      number<float>("ve.lr", ACC(c.ve.lr)),
      array<float, 4>("ve.delta_scale", [](TrainConfig& c) { return c.ve.delta_scale; }),
      number<int>("ve.batch", ACC(c.ve_batch)),
      number<int>("ve.train_steps", ACC(c.ve_train_steps)),
      number<int>("ve.min_transitions", ACC(c.ve_min_transitions)),
      number<int>("sim.horizon", ACC(c.sim_horizon)),
      text("sim.start", ACC(c.sim_start)),
      number<double>("sr.constant", ACC(c.sr.constant)),
      number<double>("sr.psi", ACC(c.sr.psi)),
      number<double>("sr.eta", ACC(c.sr.eta)),
      number<double>("sr.ep_min", ACC(c.sr.ep_min)),
      number<double>("sr.ep_max", ACC(c.sr.ep_max)),
      number<double>("seb.capacity_fraction", ACC(c.seb_capacity_fraction)),
      number<double>("seb.max_batch_fraction", ACC(c.seb_max_batch_fraction)),
      number<double>("pt.threshold", ACC(c.pt.threshold)),
      number<int>("pt.exit_consecutive", ACC(c.pt.exit_consecutive)),
      number<int>("pt.max_sim_episodes", ACC(c.pt.max_sim_episodes)),
      number<int>("gate.episodes", ACC(c.gate.episodes)),
      number<int>("gate.horizon", ACC(c.gate.horizon)),
      number<double>("gate.restore_below", ACC(c.gate.restore_below)),
      number<int>("gate.arm_score", ACC(c.gate.arm_score)),
      number<double>("rollout.per_real_step", ACC(c.rollout.per_real_step)),
      number<int>("rollout.length", ACC(c.rollout.length)),
      number<int>("rollout.retention_steps", ACC(c.rollout.retention_steps)),
      number<double>("rollout.max_share", ACC(c.rollout.max_share)),
      number<double>("rollout.error_good", ACC(c.rollout.error_good)),
      number<double>("rollout.error_bad", ACC(c.rollout.error_bad)),
      number<double>("budget.updates_per_real_step", ACC(c.budget.updates_per_real_step)),
      number<int>("budget.hold_episodes", ACC(c.budget.hold_episodes)),
      number<double>("budget.hold_fraction", ACC(c.budget.hold_fraction)),
      number<double>("budget.matched_factor", ACC(c.budget.matched_factor)),
      number<float>("td3.target_noise", ACC(c.td3.target_noise)),
      number<float>("td3.target_noise_clip", ACC(c.td3.target_noise_clip)),
      number<int>("td3.policy_delay", ACC(c.td3.policy_delay)),
      number<double>("reward.theta_weight", ACC(c.reward.theta_weight)),
      number<double>("reward.x_weight", ACC(c.reward.x_weight)),
      number<int>("eval.episodes", ACC(c.final_eval.episodes)),
      number<double>("eval.pass_fraction", ACC(c.final_eval.pass_fraction)),
      number<int>("export.bridge_horizon_steps", ACC(c.bridge_horizon_steps)),
      array<double, 4>("export.lqr_q", [](TrainConfig& c) { return c.lqr.q.data(); }),
      number<double>("export.lqr_r", ACC(c.lqr.r)),
  };
  return f;
}

#undef ACC

void flatten(const toml::table& t, const std::string& prefix, TrainConfig& c,
             const std::string& path) {
  for (const auto& [k, node] : t) {
    const std::string key = prefix.empty() ? std::string(k.str()) : prefix + "." + std::string(k.str());
    if (const auto* sub = node.as_table()) {
      flatten(*sub, key, c, path);
      continue;
    }
    std::string value;
    if (const auto* arr = node.as_array()) {
      for (const auto& el : *arr) {
        std::ostringstream os;
        if (const auto* s = el.as_string()) os << s->get();
        else if (const auto* i = el.as_integer()) os << i->get();
        else if (const auto* d = el.as_floating_point()) os << fmt(d->get());
        else throw std::invalid_argument(path + ": " + key + ": unsupported array element");
        value += (value.empty() ? "" : ",") + os.str();
      }
    } else if (const auto* s = node.as_string()) {
      value = s->get();
    } else if (const auto* i = node.as_integer()) {
      value = std::to_string(i->get());
    } else if (const auto* d = node.as_floating_point()) {
      value = fmt(d->get());
    } else if (const auto* b = node.as_boolean()) {
      value = b->get() ? "true" : "false";
    } else {
      throw std::invalid_argument(path + ": " + key + ": unsupported value type");
    }
    try {
      set_config_value(c, key, value);
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument(path + ": " + e.what());
    }
  }
}

}  // namespace

void set_config_value(TrainConfig& c, const std::string& key, const std::string& value) {
  for (const auto& f : fields()) {
    if (f.key == key) {
      f.set(c, value);
      return;
    }
  }
  throw std::invalid_argument("unknown config key '" + key + "'");
}

void load_config_file(TrainConfig& c, const std::string& path) {
  toml::table t;
  try {
    t = imb::toml_file::parse_ascii(path);  // toml++ 3.3: UB on some non-ASCII input
  } catch (const toml::parse_error& e) {
    std::ostringstream os;
    os << path << ":" << e.source().begin.line << ": " << e.description();
    throw std::invalid_argument(os.str());
  }
  flatten(t, "", c, path);
}

std::string config_to_toml(const TrainConfig& c) {
  std::string out = "# imb train: resolved configuration (every key; docs/trainer.md)\n";
  std::string section;
  for (const auto& f : fields()) {
    const auto dot = f.key.find('.');
    const std::string sec = f.key.substr(0, dot);
    if (sec != section) {
      out += "\n[" + sec + "]\n";
      section = sec;
    }
    out += f.key.substr(dot + 1) + " = " + f.get(c) + "\n";
  }
  return out;
}

std::vector<std::string> config_keys() {
  std::vector<std::string> k;
  for (const auto& f : fields()) k.push_back(f.key);
  return k;
}

void validate_config(const TrainConfig& c) {
  auto need = [](bool ok, const std::string& what) {
    if (!ok) throw std::invalid_argument(what);
  };
  variant_by_name(c.variant);
  need(c.episodes >= 1, "run.episodes must be >= 1");
  need(c.max_minutes >= 0, "run.max_minutes must be >= 0");
  need(c.plant.friction >= 0, "plant.friction must be >= 0");
  need(c.plant.max_steps >= 1, "plant.max_steps must be >= 1");
  for (float s : c.obs_scale) need(s > 0, "obs.scale entries must be > 0");
  for (float s : c.ve.delta_scale) need(s > 0, "ve.delta_scale entries must be > 0");
  need(c.ddpg.actor_lr > 0 && c.ddpg.critic_lr > 0 && c.ve.lr > 0, "learning rates must be > 0");
  need(c.ddpg.gamma > 0 && c.ddpg.gamma < 1, "ddpg.gamma must be in (0, 1)");
  need(c.ddpg.tau > 0 && c.ddpg.tau <= 1, "ddpg.tau must be in (0, 1]");
  need(c.batch >= 1 && c.ve_batch >= 1, "batch sizes must be >= 1");
  need(c.updates_per_step >= 0, "ddpg.updates_per_step must be >= 0");
  need(c.min_updates_per_episode >= 0 && c.max_updates_per_episode >= c.min_updates_per_episode,
       "need 0 <= ddpg.min_updates_per_episode <= ddpg.max_updates_per_episode");
  need(c.learning_starts >= 1, "ddpg.learning_starts must be >= 1");
  need(c.warmup_steps >= 0, "ddpg.warmup_steps must be >= 0");
  need(c.buffer_capacity >= 1000, "ddpg.buffer_capacity must be >= 1000");
  need(c.noise.sigma >= 0, "noise.sigma must be >= 0");
  need(c.ve_train_steps >= 0 && c.ve_min_transitions >= 1, "ve.train_steps >= 0, ve.min_transitions >= 1");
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
  need(c.lqr.r > 0, "export.lqr_r must be > 0");
  need(c.gate.episodes >= 1 && c.gate.episodes <= 100, "gate.episodes in 1..100");
  need(c.gate.horizon >= 0, "gate.horizon must be >= 0 (0 = plant.max_steps)");
  need(c.gate.arm_score >= 1, "gate.arm_score must be >= 1");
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
  need(c.td3.target_noise >= 0 && c.td3.target_noise_clip >= 0, "td3.target_noise and td3.target_noise_clip >= 0");
  need(c.td3.policy_delay >= 1 && c.td3.policy_delay <= 100, "td3.policy_delay in 1..100");
  need(c.reward.theta_weight >= 0 && c.reward.x_weight >= 0, "reward weights must be >= 0");
  need(c.final_eval.episodes >= 0 && c.final_eval.episodes <= 100000, "eval.episodes in 0..100000");
  need(c.final_eval.pass_fraction >= 0 && c.final_eval.pass_fraction <= 1, "eval.pass_fraction in [0, 1]");
}

}  // namespace imb::train
