#include "tools/train/train_config.hpp"

#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <type_traits>
#include <utility>
#include <sstream>
#include <stdexcept>
#include <toml++/toml.h>

#include "core/blob/blob_reader.hpp"
#include "tools/common/toml_file.hpp"

namespace imb::train {

namespace {
std::vector<Variant> all_variants() {
  // name, ve, sr, seb, pt, gate, rollouts, td3, per_real_step, matched, ensemble, error_sr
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
      {"imb-ens", true, SrKind::variable, true, true, true, false, false, false, false, true},
      {"imb-gated-early", true, SrKind::variable, true, true, true, false, false, false, false, false, true},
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

// Hidden-layer widths: a non-empty list of integers in 1..256.
struct Widths {
  std::vector<int>& v;
};
struct ConstWidths {
  const std::vector<int>& v;
};
Widths widths(std::vector<int>& v) { return {v}; }
ConstWidths widths(const std::vector<int>& v) { return {v}; }

// The one table of configuration keys: each key with the member it sets, in
// the order config.toml lists them. The member's type picks the parser and
// the writer below; `Config` is TrainConfig or const TrainConfig.
template <class Config, class Visit>
void for_each_key(Config& c, Visit&& key) {
  key("run.variant", c.variant);
  key("run.seed", c.seed);
  key("run.episodes", c.episodes);
  key("run.max_minutes", c.max_minutes);
  key("run.record_wall_time", c.record_wall_time);
  key("plant.friction", c.plant.friction);
  key("plant.max_steps", c.plant.max_steps);
  key("obs.scale", c.obs_scale);
  key("ddpg.actor_hidden", widths(c.ddpg.actor_hidden));
  key("ddpg.critic_hidden", widths(c.ddpg.critic_hidden));
  key("ddpg.actor_lr", c.ddpg.actor_lr);
  key("ddpg.critic_lr", c.ddpg.critic_lr);
  key("ddpg.gamma", c.ddpg.gamma);
  key("ddpg.tau", c.ddpg.tau);
  key("ddpg.final_init", c.ddpg.final_init);
  key("ddpg.batch", c.batch);
  key("ddpg.updates_per_step", c.updates_per_step);
  key("ddpg.min_updates_per_episode", c.min_updates_per_episode);
  key("ddpg.max_updates_per_episode", c.max_updates_per_episode);
  key("ddpg.learning_starts", c.learning_starts);
  key("ddpg.warmup_steps", c.warmup_steps);
  key("ddpg.buffer_capacity", c.buffer_capacity);
  key("ddpg.reward_scale", c.reward_scale);
  key("noise.kind", c.noise.kind);
  key("noise.sigma", c.noise.sigma);
  key("noise.ou_theta", c.noise.ou_theta);
  key("noise.ou_dt", c.noise.ou_dt);
  key("ve.hidden", widths(c.ve.hidden));
  key("ve.lr", c.ve.lr);
  key("ve.delta_scale", c.ve.delta_scale);
  key("ve.batch", c.ve_batch);
  key("ve.train_steps", c.ve_train_steps);
  key("ve.min_transitions", c.ve_min_transitions);
  key("ve.ensemble", c.ve_ensemble);
  key("ve.validation_share", c.ve_validation_share);
  key("sim.horizon", c.sim_horizon);
  key("sim.start", c.sim_start);
  key("sr.constant", c.sr.constant);
  key("sr.psi", c.sr.psi);
  key("sr.eta", c.sr.eta);
  key("sr.ep_min", c.sr.ep_min);
  key("sr.ep_max", c.sr.ep_max);
  key("sr.error_gated", c.sr_error_gated);
  key("seb.capacity_fraction", c.seb_capacity_fraction);
  key("seb.max_batch_fraction", c.seb_max_batch_fraction);
  key("pt.threshold", c.pt.threshold);
  key("pt.exit_consecutive", c.pt.exit_consecutive);
  key("pt.max_sim_episodes", c.pt.max_sim_episodes);
  key("gate.episodes", c.gate.episodes);
  key("gate.horizon", c.gate.horizon);
  key("gate.restore_below", c.gate.restore_below);
  key("gate.arm_score", c.gate.arm_score);
  key("rollout.per_real_step", c.rollout.per_real_step);
  key("rollout.length", c.rollout.length);
  key("rollout.retention_steps", c.rollout.retention_steps);
  key("rollout.max_share", c.rollout.max_share);
  key("rollout.error_good", c.rollout.error_good);
  key("rollout.error_bad", c.rollout.error_bad);
  key("rollout.max_disagreement", c.rollout.max_disagreement);
  key("budget.per_real_step", c.budget.per_real_step);
  key("budget.updates_per_real_step", c.budget.updates_per_real_step);
  key("budget.hold_episodes", c.budget.hold_episodes);
  key("budget.hold_fraction", c.budget.hold_fraction);
  key("budget.hold_lr_fraction", c.budget.hold_lr_fraction);
  key("budget.matched_factor", c.budget.matched_factor);
  key("td3.enabled", c.td3.enabled);
  key("td3.target_noise", c.td3.target_noise);
  key("td3.target_noise_clip", c.td3.target_noise_clip);
  key("td3.policy_delay", c.td3.policy_delay);
  key("reward.theta_weight", c.reward.theta_weight);
  key("reward.x_weight", c.reward.x_weight);
  key("eval.episodes", c.final_eval.episodes);
  key("eval.pass_fraction", c.final_eval.pass_fraction);
  key("export.bridge_horizon_steps", c.bridge_horizon_steps);
  key("export.lqr_q", c.lqr.q);
  key("export.lqr_r", c.lqr.r);
}

const char* noise_kind_name(NoiseKind k) {
  return k == NoiseKind::none ? "none" : k == NoiseKind::gaussian ? "gaussian" : "ou";
}

// ---- values as text (--set key=value; the writer of config.toml) ----------

template <class T>
void integer_in_range(const std::string& key, const std::string& v, std::int64_t x, T& out) {
  if (x < static_cast<std::int64_t>(std::numeric_limits<T>::min()) ||
      x > static_cast<std::int64_t>(std::numeric_limits<T>::max()))
    bad(key, v, "an integer in range");
  out = static_cast<T>(x);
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

void from_text(const std::string&, const std::string& v, std::string& out) { out = trim(v); }
void from_text(const std::string& key, const std::string& v, bool& out) {
  const std::string t = trim(v);
  if (t == "true" || t == "1") out = true;
  else if (t == "false" || t == "0") out = false;
  else bad(key, v, "true or false");
}
template <class T>
  requires std::is_integral_v<T>
void from_text(const std::string& key, const std::string& v, T& out) {
  integer_in_range(key, v, parse_i64(key, v), out);
}
template <class T>
  requires std::is_floating_point_v<T>
void from_text(const std::string& key, const std::string& v, T& out) {
  out = static_cast<T>(parse_f64(key, v));
}
constexpr const char* kByVariant = "variant";
void from_text(const std::string& key, const std::string& v, VariantSwitch& out) {
  const std::string t = trim(v);
  if (t == kByVariant) {
    out = VariantSwitch::by_variant;
    return;
  }
  bool on = false;
  try {
    from_text(key, t, on);
  } catch (const std::invalid_argument&) {
    bad(key, v, "true, false or \"variant\"");
  }
  out = on ? VariantSwitch::on : VariantSwitch::off;
}
void from_text(const std::string&, const std::string& v, NoiseKind& out) {
  out = parse_noise_kind(trim(v));
}
template <class T, std::size_t N>
void fixed_list_from_text(const std::string& key, const std::string& v, T* out) {
  const auto items = split_list(v);
  if (items.size() != N) bad(key, v, "a list of 4 numbers");
  for (std::size_t i = 0; i < N; ++i) out[i] = static_cast<T>(parse_f64(key, items[i]));
}
template <class T, std::size_t N>
void from_text(const std::string& key, const std::string& v, T (&out)[N]) {
  fixed_list_from_text<T, N>(key, v, out);
}
template <class T, std::size_t N>
void from_text(const std::string& key, const std::string& v, std::array<T, N>& out) {
  fixed_list_from_text<T, N>(key, v, out.data());
}
void from_text(const std::string& key, const std::string& v, Widths out) {
  std::vector<int> w;
  for (const auto& it : split_list(v)) {
    const auto x = parse_i64(key, it);
    if (x < 1 || x > 256) bad(key, v, "a list of layer widths in 1..256");
    w.push_back(static_cast<int>(x));
  }
  if (w.empty()) bad(key, v, "at least one hidden layer");
  out.v = w;
}

std::string to_text(const std::string& v) { return "\"" + v + "\""; }
std::string to_text(bool v) { return v ? "true" : "false"; }
template <class T>
  requires std::is_integral_v<T>
std::string to_text(T v) {
  return std::to_string(v);
}
std::string to_text(double v) { return fmt(v); }
std::string to_text(float v) { return fmt(v); }
std::string to_text(NoiseKind k) { return to_text(std::string(noise_kind_name(k))); }
std::string to_text(VariantSwitch v) {
  return v == VariantSwitch::by_variant ? to_text(std::string(kByVariant)) : to_text(v == VariantSwitch::on);
}
template <class Range>
std::string list_text(const Range& r) {
  std::string s = "[";
  bool first = true;
  for (const auto& x : r) {
    s += (first ? "" : ", ") + to_text(x);
    first = false;
  }
  return s + "]";
}
template <class T, std::size_t N>
std::string to_text(const T (&v)[N]) {
  return list_text(v);
}
template <class T, std::size_t N>
std::string to_text(const std::array<T, N>& v) {
  return list_text(v);
}
std::string to_text(ConstWidths w) { return list_text(w.v); }

// ---- values from a TOML file: typed, no detour through text ---------------

struct NodeReader {
  const std::string& path;
  const std::string& key;
  const toml::node& node;

  [[noreturn]] void fail(const std::string& what) const {
    const auto line = node.source().begin.line;
    throw std::invalid_argument(path + ":" + (line ? std::to_string(line) + ":" : std::string()) + " " + key +
                                ": expected " + what);
  }

  double number(const toml::node& n) const {
    const std::optional<double> x = toml_file::finite_number(n);
    if (!x) fail("a finite number");
    return *x;
  }

  void read(std::string& out) const {
    if (!node.is_string()) fail("a string");
    out = node.as_string()->get();
  }
  void read(bool& out) const {
    if (!node.is_boolean()) fail("true or false");
    out = node.as_boolean()->get();
  }
  template <class T>
    requires std::is_integral_v<T>
  void read(T& out) const {
    const std::optional<std::int64_t> x = toml_file::exact_integer(node);
    if (!x) fail("an integer");
    if (*x < static_cast<std::int64_t>(std::numeric_limits<T>::min()) ||
        *x > static_cast<std::int64_t>(std::numeric_limits<T>::max()))
      fail("an integer in range");
    out = static_cast<T>(*x);
  }
  template <class T>
    requires std::is_floating_point_v<T>
  void read(T& out) const {
    out = static_cast<T>(number(node));
  }
  void read(VariantSwitch& out) const {
    if (node.is_boolean()) {
      out = node.as_boolean()->get() ? VariantSwitch::on : VariantSwitch::off;
      return;
    }
    if (!node.is_string() || node.as_string()->get() != kByVariant) fail("true, false or \"variant\"");
    out = VariantSwitch::by_variant;
  }
  void read(NoiseKind& out) const {
    std::string name;
    read(name);
    try {
      out = parse_noise_kind(name);
    } catch (const std::invalid_argument&) {
      fail("none, gaussian or ou");
    }
  }
  template <class T>
  void read_fixed(T* out, std::size_t n) const {
    const toml::array* a = node.as_array();
    if (a == nullptr || a->size() != n) fail("a list of " + std::to_string(n) + " numbers");
    for (std::size_t i = 0; i < n; ++i) out[i] = static_cast<T>(number(*a->get(i)));
  }
  template <class T, std::size_t N>
  void read(T (&out)[N]) const {
    read_fixed(out, N);
  }
  template <class T, std::size_t N>
  void read(std::array<T, N>& out) const {
    read_fixed(out.data(), N);
  }
  void read(Widths out) const {
    const toml::array* a = node.as_array();
    if (a == nullptr || a->empty()) fail("a non-empty list of layer widths in 1..256");
    std::vector<int> w;
    for (const toml::node& el : *a) {
      const std::optional<std::int64_t> x = toml_file::exact_integer(el);
      if (!x || *x < 1 || *x > 256) fail("a non-empty list of layer widths in 1..256");
      w.push_back(static_cast<int>(*x));
    }
    out.v = w;
  }
};

// Sets `name` from a TOML node; false when there is no such key.
bool set_from_node(TrainConfig& c, const std::string& name, const toml::node& node, const std::string& path) {
  bool found = false;
  for_each_key(c, [&](const char* key, auto&& member) {
    if (found || name != key) return;
    found = true;
    NodeReader{path, name, node}.read(member);
  });
  return found;
}

void read_table(const toml::table& t, const std::string& prefix, TrainConfig& c, const std::string& path) {
  for (const auto& [k, node] : t) {
    const std::string key = prefix.empty() ? std::string(k.str()) : prefix + "." + std::string(k.str());
    if (const auto* sub = node.as_table()) {
      read_table(*sub, key, c, path);
      continue;
    }
    if (!set_from_node(c, key, node, path)) {
      const auto line = node.source().begin.line;
      throw std::invalid_argument(path + ":" + (line ? std::to_string(line) + ":" : std::string()) +
                                  " unknown config key '" + key + "'");
    }
  }
}

}  // namespace

void set_config_value(TrainConfig& c, const std::string& key, const std::string& value) {
  bool found = false;
  for_each_key(c, [&](const char* name, auto&& member) {
    if (found || key != name) return;
    found = true;
    from_text(key, value, member);
  });
  if (!found) throw std::invalid_argument("unknown config key '" + key + "'");
}

void load_config_file(TrainConfig& c, const std::string& path) {
  read_table(toml_file::parse_strict(path), "", c, path);
}

std::string config_to_toml(const TrainConfig& c) {
  std::string out = "# imb train: resolved configuration (every key; docs/trainer.md)\n";
  std::string section;
  for_each_key(c, [&](const std::string& key, const auto& member) {
    const auto dot = key.find('.');
    const std::string sec = key.substr(0, dot);
    if (sec != section) {
      out += "\n[" + sec + "]\n";
      section = sec;
    }
    out += key.substr(dot + 1) + " = " + to_text(member) + "\n";
  });
  return out;
}

std::vector<std::string> config_keys() {
  std::vector<std::string> k;
  const TrainConfig defaults;
  for_each_key(defaults, [&](const char* key, const auto&) { k.push_back(key); });
  return k;
}

namespace {

// Every check of validate_config but the variant's.
void check_values(const TrainConfig& c) {
  auto need = [](bool ok, const std::string& what) {
    if (!ok) throw std::invalid_argument(what);
  };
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
  need(c.budget.hold_lr_fraction > 0 && c.budget.hold_lr_fraction <= 1, "budget.hold_lr_fraction in (0, 1]");
  need(c.td3.target_noise >= 0 && c.td3.target_noise_clip >= 0, "td3.target_noise and td3.target_noise_clip >= 0");
  need(c.td3.policy_delay >= 1 && c.td3.policy_delay <= 100, "td3.policy_delay in 1..100");
  need(c.reward.theta_weight >= 0 && c.reward.x_weight >= 0, "reward weights must be >= 0");
  need(c.final_eval.episodes >= 0 && c.final_eval.episodes <= 100000, "eval.episodes in 0..100000");
  need(c.final_eval.pass_fraction >= 0 && c.final_eval.pass_fraction <= 1, "eval.pass_fraction in [0, 1]");
}

}  // namespace

void validate_config(const TrainConfig& c) {
  variant_by_name(c.variant);
  check_values(c);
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
