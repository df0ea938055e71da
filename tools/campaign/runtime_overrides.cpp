// TOML overrides of the control configuration, so thresholds can be tuned
// per blob without recompiling, for any plant (runtime_overrides.hpp). Unknown keys, non-finite numbers, fractions
// for integer keys and values out of range are errors naming the file and key.
#include <cstdint>
#include <initializer_list>
#include <stdexcept>
#include <string_view>
#include <type_traits>
#include <toml++/toml.h>

#include "tools/campaign/runtime_overrides.hpp"
#include "tools/common/number_parse.hpp"
#include "tools/common/quoted_text.hpp"
#include "tools/common/toml_file.hpp"

namespace imb::campaign {
namespace {

constexpr double kMaxThreshold = 1e6;  // array thresholds: positive, finite, and well inside float

struct OverrideReader {
  const std::string& path;
  const toml::table& root;
  const fault::ChannelNames& channels;

  [[noreturn]] void fail(std::string_view key, const std::string& what) const {
    throw std::runtime_error(path + ": '" + std::string(key) + "' " + what);
  }

  // Range checks by the one numeric checker (tools/common/number_parse.hpp),
  // into the member's own type: "PATH: bad value 'V' for 'KEY': expected …".
  template <class F>
  void checked(std::string_view key, F&& check) const {
    try {
      check("'" + std::string(key) + "'");
    } catch (const std::invalid_argument& e) {
      throw std::runtime_error(path + ": " + e.what());
    }
  }

  // A TOML integer in [lo, hi]; `1.7`, `nan` or a string are refused, not cast.
  template <class T>
  void integer(std::string_view key, T& out, std::type_identity_t<T> lo, std::type_identity_t<T> hi) const {
    const toml::node* n = root.get(key);
    if (!n) return;
    const std::optional<std::int64_t> v = toml_file::exact_integer(*n);
    if (!v) fail(key, "must be an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
    checked(key, [&](const std::string& what) { out = imb::number::integer_in_range<T>(*v, what, lo, hi); });
  }

  // A finite number in [lo, hi] (NaN and inf are refused).
  void number(std::string_view key, float& out, float lo, float hi) const {
    const toml::node* n = root.get(key);
    if (!n) return;
    const std::optional<double> v = toml_file::finite_number(*n);
    if (!v)
      fail(key, "must be a finite number in [" + imb::number::format_number(lo) + ", " +
                    imb::number::format_number(hi) + "]");
    checked(key, [&](const std::string& what) {
      out = imb::number::real_in_range<float>(*v, imb::number::format_number(*v), what, lo, hi);
    });
  }

  // One positive number per channel: an array in the channels' order, or a
  // table of channel names (a channel left out keeps its value).
  void vec(std::string_view key, std::span<float> out) const {
    const toml::node* n = root.get(key);
    if (!n) return;
    std::string names;
    for (const auto& c : channels) names += (names.empty() ? "" : ", ") + c;
    const std::string shape = "must be an array of " + std::to_string(out.size()) + " numbers [" + names +
                              "] or a table of those channel names";
    const auto take = [&](const toml::node& v, std::size_t i) {
      const std::optional<double> x = toml_file::finite_number(v);
      if (!x || !(*x > 0 && *x <= kMaxThreshold))
        fail(key, "must hold finite positive numbers up to " + std::to_string(kMaxThreshold));
      out[i] = static_cast<float>(*x);
    };
    if (const toml::array* a = n->as_array()) {
      if (a->size() != out.size()) fail(key, shape);
      for (std::size_t i = 0; i < out.size(); ++i) take(*a->get(i), i);
    } else if (const toml::table* t = n->as_table()) {
      for (const auto& [k, v] : *t) {
        std::size_t i = 0;
        while (i < channels.size() && channels[i] != k.str()) ++i;
        if (i == channels.size()) fail(key, shape + ": no channel " + quoted_text(std::string(k.str())));
        take(v, i);
      }
    } else {
      fail(key, shape);
    }
  }
};

void refuse_unknown_keys(const std::string& path, const toml::table& root) {
  const std::initializer_list<std::string_view> kKeys = {
      "bridge_horizon_steps", "stop_after_steps", "trust_samples", "settle_steps", "envelope_debounce",
      "bridge_debounce", "guard_abs", "recovery_abs", "residual_abs", "residual_growth", "drift_abs",
      "drift_decay", "max_step", "range_abs", "max_age_us", "frozen_samples", "actuator_max_delta",
      "brake_gain", "isolation_slack", "isolation_level", "isolation_cap", "isolation_offset_gain", "isolation_learn_level"};
  if (const auto key = toml_file::unknown_key(root, kKeys))
    throw std::runtime_error(path + ": unknown key " + quoted_text(*key));
}

// docs/runtime.md: the stop horizon is the bridging horizon plus
// stop_after_steps. A key left out keeps its current value, so raising
// bridge_horizon_steps alone moves the stop horizon with it.
void read_horizons(const OverrideReader& in, const OverrideTargets& cfg) {
  const std::uint64_t period = cfg.period_ticks == 0 ? 1 : cfg.period_ticks;
  const imbrt::FailsafeConfig& f = cfg.failsafe;
  std::uint64_t bridge_steps = f.bridge_horizon_ticks / period;
  std::uint64_t after_steps = f.stop_horizon_ticks > f.bridge_horizon_ticks
                                  ? (f.stop_horizon_ticks - f.bridge_horizon_ticks) / period
                                  : 0;
  const bool bridge_given = in.root.get("bridge_horizon_steps") != nullptr;
  const bool after_given = in.root.get("stop_after_steps") != nullptr;
  if (!bridge_given && !after_given) return;
  in.integer("bridge_horizon_steps", bridge_steps, 0, 100000);
  in.integer("stop_after_steps", after_steps, 0, 100000);
  const std::uint64_t stop_ticks = (bridge_steps + after_steps) * period;
  if (stop_ticks > 0xFFFFFFFFu)
    in.fail(after_given ? "stop_after_steps" : "bridge_horizon_steps",
            "makes the stop horizon (" + std::to_string(bridge_steps + after_steps) +
                " steps) longer than the 32-bit tick counter can time");
  cfg.failsafe.bridge_horizon_ticks = static_cast<std::uint32_t>(bridge_steps * period);
  cfg.failsafe.stop_horizon_ticks = static_cast<std::uint32_t>(stop_ticks);
}

}  // namespace

void apply_runtime_overrides(const std::string& path, const OverrideTargets& cfg) {
  const toml::table root = toml_file::parse_strict(path);
  refuse_unknown_keys(path, root);
  const OverrideReader in{path, root, cfg.channels};
  read_horizons(in, cfg);
  in.integer("trust_samples", cfg.failsafe.trust_samples, 1, 1000);
  in.integer("settle_steps", cfg.failsafe.settle_steps, 0, 10000);
  in.integer("envelope_debounce", cfg.failsafe.envelope_debounce, 1, 1000);
  in.integer("bridge_debounce", cfg.failsafe.bridge_debounce, 1, 1000);
  in.vec("guard_abs", cfg.guard_abs);
  in.vec("recovery_abs", cfg.recovery_abs);
  in.vec("residual_abs", cfg.residual_abs);
  in.number("residual_growth", cfg.residual_growth, 0, 100);
  in.vec("drift_abs", cfg.drift_abs);
  in.number("drift_decay", cfg.drift_decay, 0, 0.999);
  in.vec("max_step", cfg.max_step);
  in.vec("range_abs", cfg.range_abs);
  in.integer("max_age_us", cfg.max_age_ticks, 0, 1'000'000'000);
  in.integer("frozen_samples", cfg.frozen_samples, 2, 60000);
  in.number("actuator_max_delta", cfg.actuator_max_delta, 0.001, 2);
  in.number("brake_gain", cfg.brake_gain, 0, 100);
  in.number("isolation_slack", cfg.isolation_slack, 0, 100);
  in.number("isolation_level", cfg.isolation_level, 0, 100);
  in.number("isolation_cap", cfg.isolation_cap, 0, 1000);
  in.number("isolation_offset_gain", cfg.isolation_offset_gain, 0, 1);
  in.number("isolation_learn_level", cfg.isolation_learn_level, 0, 1000);
}

}  // namespace imb::campaign
