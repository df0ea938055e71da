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

#include "tools/common/number_parse.hpp"
#include "tools/common/toml_file.hpp"
#include "tools/train/trainer_plants.hpp"

namespace imb::train {

namespace {

[[noreturn]] void bad(const std::string& key, const std::string& v, const std::string& what) {
  number::refuse(v, key, what);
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
  while (std::getline(ss, item, ',')) out.push_back(trim(item));  // an empty item is refused by its parser
  if (!t.empty() && t.back() == ',') out.emplace_back();          // getline drops a trailing empty item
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
constexpr int kMaxLayerWidth = 256;
struct Widths {
  std::vector<int>& v;
};
struct ConstWidths {
  const std::vector<int>& v;
};
Widths widths(std::vector<int>& v) { return {v}; }
ConstWidths widths(const std::vector<int>& v) { return {v}; }

// Lists sized by the plant: one number per observation channel, or per LQR
// coordinate (sim/<plant>.hpp); the length is checked when a value is read.
enum class Sized { per_channel, per_lqr_coordinate };
template <class Vec>
struct Channels {
  Vec& v;
  const std::string& plant;
  Sized sized;
};
template <class T>
Channels<std::vector<T>> channels(std::vector<T>& v, const TrainConfig& c, Sized s) {
  return {v, c.plant.id, s};
}
template <class T>
Channels<const std::vector<T>> channels(const std::vector<T>& v, const TrainConfig& c, Sized s) {
  return {v, c.plant.id, s};
}
// The length the plant wants, and its words; 0 for an unknown plant (refused by validate_config).
std::pair<std::size_t, std::string> wanted_length(const std::string& plant, Sized s) {
  if (!is_trainer_plant(plant)) return {0, ""};
  const TrainerPlant& p = trainer_plant(plant);
  const bool lqr = s == Sized::per_lqr_coordinate;
  const std::size_t n = static_cast<std::size_t>(lqr ? p.lqr_dim : p.dim);
  return {n, "a list of " + std::to_string(n) + " numbers (one per " + (lqr ? "LQR coordinate" : "channel") +
                 " of plant '" + p.id + "')"};
}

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
  key("plant.id", c.plant.id);
  key("plant.friction", c.plant.friction);
  key("plant.max_steps", c.plant.max_steps);
  key("obs.scale", channels(c.obs_scale, c, Sized::per_channel));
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
  key("ve.delta_scale", channels(c.ve.delta_scale, c, Sized::per_channel));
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
  key("export.lqr_q", channels(c.lqr.q, c, Sized::per_lqr_coordinate));
  key("export.lqr_r", c.lqr.r);
}

const char* noise_kind_name(NoiseKind k) {
  return k == NoiseKind::none ? "none" : k == NoiseKind::gaussian ? "gaussian" : "ou";
}

// Keys that set how a run executes, not what it computes (results are the
// same bits for any value): accepted in files and --set, not in config.toml.
template <class Config, class Visit>
void for_each_execution_key(Config& c, Visit&& key) {
  key("run.threads", c.threads);
}

// ---- values as text (--set key=value; the writer of config.toml) ----------

void from_text(const std::string&, const std::string& v, std::string& out) { out = trim(v); }
void from_text(const std::string& key, const std::string& v, bool& out) {
  const std::string t = trim(v);
  if (t == "true" || t == "1") out = true;
  else if (t == "false" || t == "0") out = false;
  else bad(key, v, "true or false");
}
// Numbers: the one parser (tools/common/number_parse.hpp), into the member's
// own type, so 1e39 for a float key is refused, not stored as inf.
template <class T>
  requires std::is_integral_v<T>
void from_text(const std::string& key, const std::string& v, T& out) {
  out = number::parse_integer<T>(trim(v), key);
}
template <class T>
  requires std::is_floating_point_v<T>
void from_text(const std::string& key, const std::string& v, T& out) {
  out = number::parse_real<T>(trim(v), key);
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
  if (items.size() != N) bad(key, v, "a list of " + std::to_string(N) + " numbers");
  for (std::size_t i = 0; i < N; ++i) out[i] = number::parse_real<T>(items[i], key);
}
template <class T, std::size_t N>
void from_text(const std::string& key, const std::string& v, T (&out)[N]) {
  fixed_list_from_text<T, N>(key, v, out);
}
template <class T, std::size_t N>
void from_text(const std::string& key, const std::string& v, std::array<T, N>& out) {
  fixed_list_from_text<T, N>(key, v, out.data());
}
// One number per channel: the length is checked against the plant (validate_config).
template <class T>
  requires std::is_floating_point_v<T>
void from_text(const std::string& key, const std::string& v, std::vector<T>& out) {
  std::vector<T> items;
  for (const auto& it : split_list(v)) items.push_back(number::parse_real<T>(it, key));
  if (items.empty()) bad(key, v, "a non-empty list of numbers");
  out = std::move(items);
}
template <class T>
void from_text(const std::string& key, const std::string& v, Channels<std::vector<T>> out) {
  std::vector<T> items;
  from_text(key, v, items);
  const auto [n, words] = wanted_length(out.plant, out.sized);
  if (n != 0 && items.size() != n) bad(key, v, words);
  out.v = std::move(items);
}
void from_text(const std::string& key, const std::string& v, Widths out) {
  std::vector<int> w;
  for (const auto& it : split_list(v)) w.push_back(number::parse_integer<int>(it, key, 1, kMaxLayerWidth));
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
template <class T>
  requires std::is_floating_point_v<T>
std::string to_text(const std::vector<T>& v) {
  return list_text(v);
}
std::string to_text(ConstWidths w) { return list_text(w.v); }
template <class T>
std::string to_text(Channels<const std::vector<T>> c) {
  return list_text(c.v);
}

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

  // A TOML number rounded into T by the one numeric checker: finite, and
  // finite in T (1e39 is not a float).
  template <class T>
  T real(const toml::node& n) const {
    const std::optional<double> x = toml_file::finite_number(n);
    if (!x) fail("a finite number");
    try {
      return number::real_in_range<T>(*x, number::format_number(*x), key);
    } catch (const std::invalid_argument&) {
      fail(std::string("a finite number in the range of a ") + (std::is_same_v<T, float> ? "float" : "double"));
    }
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
    try {
      out = number::integer_in_range<T>(*x, key);
    } catch (const std::invalid_argument&) {
      fail(number::integer_expected<T>(std::numeric_limits<T>::min(), std::numeric_limits<T>::max()));
    }
  }
  template <class T>
    requires std::is_floating_point_v<T>
  void read(T& out) const {
    out = real<T>(node);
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
    for (std::size_t i = 0; i < n; ++i) out[i] = real<T>(*a->get(i));
  }
  template <class T, std::size_t N>
  void read(T (&out)[N]) const {
    read_fixed(out, N);
  }
  template <class T, std::size_t N>
  void read(std::array<T, N>& out) const {
    read_fixed(out.data(), N);
  }
  template <class T>
    requires std::is_floating_point_v<T>
  void read(std::vector<T>& out) const {
    const toml::array* a = node.as_array();
    if (a == nullptr || a->empty()) fail("a non-empty list of numbers");
    std::vector<T> items;
    for (const toml::node& el : *a) items.push_back(real<T>(el));
    out = std::move(items);
  }
  template <class T>
  void read(Channels<std::vector<T>> out) const {
    std::vector<T> items;
    read(items);
    const auto [n, words] = wanted_length(out.plant, out.sized);
    if (n != 0 && items.size() != n) fail(words);
    out.v = std::move(items);
  }
  void read(Widths out) const {
    const toml::array* a = node.as_array();
    if (a == nullptr || a->empty()) fail("a non-empty list of layer widths in 1..256");
    std::vector<int> w;
    for (const toml::node& el : *a) {
      const std::optional<std::int64_t> x = toml_file::exact_integer(el);
      if (!x || *x < 1 || *x > kMaxLayerWidth) fail("a non-empty list of layer widths in 1..256");
      w.push_back(static_cast<int>(*x));
    }
    out.v = w;
  }
};

// Sets `name` from a TOML node; false when there is no such key.
bool set_from_node(TrainConfig& c, const std::string& name, const toml::node& node, const std::string& path) {
  bool found = false;
  const auto visit = [&](const char* key, auto&& member) {
    if (found || name != key) return;
    found = true;
    NodeReader{path, name, node}.read(member);
  };
  for_each_key(c, visit);
  for_each_execution_key(c, visit);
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
                                  " unknown config key " + quoted_text(key));
    }
  }
}

}  // namespace

void set_config_value(TrainConfig& c, const std::string& key, const std::string& value) {
  bool found = false;
  const auto visit = [&](const char* name, auto&& member) {
    if (found || key != name) return;
    found = true;
    from_text(key, value, member);
  };
  for_each_key(c, visit);
  for_each_execution_key(c, visit);
  if (!found) throw std::invalid_argument("unknown config key " + quoted_text(key));
}

// A file that names another plant starts from that plant's defaults (its
// obs.scale, ve.delta_scale, ... have that plant's channels).
void load_config_file(TrainConfig& c, const std::string& path) {
  const toml::table table = toml_file::parse_strict(path);
  const toml::node* id = table.at_path("plant.id").node();
  if (id != nullptr && id->is_string() && id->as_string()->get() != c.plant.id) {
    try {
      apply_plant_defaults(c, id->as_string()->get());
    } catch (const std::invalid_argument& e) {
      const auto line = id->source().begin.line;
      throw std::invalid_argument(path + ":" + (line ? std::to_string(line) + ":" : std::string()) + " plant.id: " +
                                  e.what());
    }
  }
  read_table(table, "", c, path);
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

}  // namespace imb::train
