// TOML overrides of the control configuration, so thresholds can be tuned
// per blob without recompiling. Unknown keys are errors.
#include <initializer_list>
#include <stdexcept>
#include <string_view>
#include <toml++/toml.h>

#include "tools/campaign/campaign.hpp"

namespace imb::campaign {
namespace {

[[noreturn]] void fail(const std::string& path, const std::string& what) {
  throw std::runtime_error(path + ": " + what);
}

void read_vec(const std::string& path, const toml::table& t, std::string_view key, imbrt::StateVector& out) {
  const toml::node* n = t.get(key);
  if (!n) return;
  const toml::array* a = n->as_array();
  if (!a || a->size() != 4) fail(path, std::string(key) + " must be an array of 4 numbers");
  for (std::size_t i = 0; i < 4; ++i) {
    auto v = a->get(i)->value<double>();
    if (!v || !(*v > 0)) fail(path, std::string(key) + " must hold positive numbers");
    out[i] = static_cast<float>(*v);
  }
}

template <class T>
void read_num(const std::string& path, const toml::table& t, std::string_view key, T& out, double lo, double hi) {
  const toml::node* n = t.get(key);
  if (!n) return;
  auto v = n->value<double>();
  if (!v || *v < lo || *v > hi) fail(path, std::string(key) + " must be a number in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
  out = static_cast<T>(*v);
}

}  // namespace

imbrt::ControlConfig load_runtime_overrides(const std::string& path, imbrt::ControlConfig cfg) {
  toml::table root;
  try {
    root = toml::parse_file(path);
  } catch (const toml::parse_error& e) {
    fail(path, std::string("TOML parse error: ") + std::string(e.description()));
  }
  const std::initializer_list<std::string_view> kKeys = {
      "bridge_horizon_steps", "stop_after_steps", "trust_samples", "settle_steps", "envelope_debounce",
      "bridge_debounce", "guard_abs", "recovery_abs", "residual_abs", "residual_growth", "drift_abs",
      "drift_decay", "max_step", "range_abs", "max_age_us", "frozen_samples", "actuator_max_delta",
      "brake_gain"};
  for (const auto& [k, v] : root) {
    bool known = false;
    for (auto key : kKeys) known = known || k.str() == key;
    if (!known) fail(path, "unknown key '" + std::string(k.str()) + "'");
  }
  const std::uint32_t period = cfg.period_ticks;
  if (root.get("bridge_horizon_steps")) {
    int steps = 0;
    read_num(path, root, "bridge_horizon_steps", steps, 0, 100000);
    cfg.failsafe.bridge_horizon_ticks = static_cast<std::uint32_t>(steps) * period;
  }
  if (root.get("stop_after_steps")) {
    int steps = 0;
    read_num(path, root, "stop_after_steps", steps, 0, 100000);
    cfg.failsafe.stop_horizon_ticks = cfg.failsafe.bridge_horizon_ticks + static_cast<std::uint32_t>(steps) * period;
  }
  read_num(path, root, "trust_samples", cfg.failsafe.trust_samples, 1, 1000);
  read_num(path, root, "settle_steps", cfg.failsafe.settle_steps, 0, 10000);
  read_num(path, root, "envelope_debounce", cfg.failsafe.envelope_debounce, 1, 1000);
  read_num(path, root, "bridge_debounce", cfg.failsafe.bridge_debounce, 1, 1000);
  read_vec(path, root, "guard_abs", cfg.envelope.guard_abs);
  read_vec(path, root, "recovery_abs", cfg.envelope.recovery_abs);
  read_vec(path, root, "residual_abs", cfg.validator.residual_abs);
  read_num(path, root, "residual_growth", cfg.validator.residual_growth, 0, 100);
  read_vec(path, root, "drift_abs", cfg.validator.drift_abs);
  read_num(path, root, "drift_decay", cfg.validator.drift_decay, 0, 0.999);
  read_vec(path, root, "max_step", cfg.validator.max_step);
  read_vec(path, root, "range_abs", cfg.validator.range_abs);
  read_num(path, root, "max_age_us", cfg.validator.max_age_ticks, 0, 1e9);
  read_num(path, root, "frozen_samples", cfg.validator.frozen_samples, 2, 60000);
  read_num(path, root, "actuator_max_delta", cfg.actuator.max_delta, 0.001, 2);
  read_num(path, root, "brake_gain", cfg.brake_gain, 0, 100);
  return cfg;
}

}  // namespace imb::campaign
