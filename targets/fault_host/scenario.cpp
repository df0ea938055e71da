// TOML → Scenario. Unknown tables or keys are errors: a typo in a scenario
// must not silently run the nominal case.
#include "targets/fault_host/scenario.hpp"

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <initializer_list>
#include <stdexcept>
#include <string_view>
#include <type_traits>
#include <toml++/toml.h>

#include "tools/common/number_parse.hpp"
#include "tools/common/toml_file.hpp"

namespace imb::fault {
namespace {

constexpr double kMaxBias = 1000;   // |bias| per channel, SI units: finite and far inside float
constexpr double kMaxSigma = 1000;  // noise σ per channel

// Every message names the file and the dotted key ("sensor.noise.sigma").
struct Reader {
  std::string file;

  [[noreturn]] void fail(const std::string& what) const {
    throw std::runtime_error(file + ": " + what);
  }

  static std::string key_path(std::string_view where, std::string_view key) {
    return where.empty() ? std::string(key) : std::string(where) + "." + std::string(key);
  }

  // 'sensor.noise.sigma', quotes included. Built by appending: GCC 12 warns
  // falsely (-Wrestrict) on "'" + std::string temporaries.
  static std::string quoted_key(std::string_view where, std::string_view key) {
    std::string q(1, '\'');
    q += key_path(where, key);
    q += '\'';
    return q;
  }

  void only(const toml::table& t, std::string_view where, std::initializer_list<std::string_view> keys) const {
    for (const auto& [k, v] : t) {
      bool known = false;
      for (auto allowed : keys) known = known || k.str() == allowed;
      if (!known)
        fail("unknown key " + quoted_key(where, k.str()) +
             (where.empty() && k.str() == "steps"
                  ? ": the episode length is the campaign's --steps, not part of a scenario"
                  : ""));
    }
  }

  const toml::table* table(const toml::table& t, std::string_view where, std::string_view key) const {
    const toml::node* n = t.get(key);
    if (n == nullptr) return nullptr;
    if (!n->is_table()) fail(quoted_key(where, key) + " must be a table");
    return n->as_table();
  }

  // A value in [lo, hi] by the one numeric checker (tools/common/number_parse.hpp);
  // empty when there is none (not a number, NaN) or it is outside; the caller's
  // error names the file and the key.
  template <class T>
  static std::optional<T> in_range(std::optional<T> v, T lo, T hi) {
    if (!v) return std::nullopt;
    try {
      if constexpr (std::is_floating_point_v<T>) return imb::number::real_in_range<T>(*v, "", "", lo, hi);
      else return imb::number::integer_in_range<T>(*v, "", lo, hi);
    } catch (const std::invalid_argument&) {
      return std::nullopt;
    }
  }

  // A finite number in [lo, hi].
  double number(const toml::table& t, std::string_view where, std::string_view key, double def, double lo,
                double hi) const {
    const toml::node* n = t.get(key);
    if (n == nullptr) return def;
    if (const auto v = in_range(toml_file::finite_number(*n), lo, hi)) return *v;
    fail(quoted_key(where, key) + " must be a number in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
  }

  std::int64_t integer(const toml::table& t, std::string_view where, std::string_view key, std::int64_t def,
                       std::int64_t lo, std::int64_t hi) const {
    const toml::node* n = t.get(key);
    if (n == nullptr) return def;
    if (const auto v = in_range(toml_file::exact_integer(*n), lo, hi)) return *v;
    fail(quoted_key(where, key) + " must be an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
  }

  std::string text(const toml::table& t, std::string_view where, std::string_view key, std::string def) const {
    const toml::node* n = t.get(key);
    if (n == nullptr) return def;
    const std::optional<std::string> v = n->value_exact<std::string>();
    if (!v) fail(quoted_key(where, key) + " must be a string");
    return *v;
  }

  // Four numbers, each in [lo, hi].
  Vec4 vec4(const toml::table& t, std::string_view where, std::string_view key, Vec4 def, double lo,
            double hi) const {
    const toml::node* n = t.get(key);
    if (n == nullptr) return def;
    const toml::array* a = n->as_array();
    const std::string what = quoted_key(where, key) + " must be an array of 4 numbers [x, x_dot, theta, "
                             "theta_dot], each in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]";
    if (a == nullptr || a->size() != 4) fail(what);
    Vec4 out{};
    for (std::size_t i = 0; i < 4; ++i) {
      const auto v = in_range(toml_file::finite_number(*a->get(i)), lo, hi);
      if (!v) fail(what);
      out[i] = *v;
    }
    return out;
  }

  ChannelMask channels(const toml::table& t, std::string_view where, ChannelMask def) const {
    const toml::node* n = t.get("channels");
    if (n == nullptr) return def;
    const std::string what = quoted_key(where, "channels") +
                             " must be a non-empty array of indices 0..3 (x, x_dot, theta, theta_dot)";
    const toml::array* a = n->as_array();
    if (a == nullptr || a->empty()) fail(what);
    ChannelMask m{false, false, false, false};
    for (const auto& e : *a) {
      const std::optional<std::int64_t> i = e.value_exact<std::int64_t>();
      if (!i || *i < 0 || *i > 3) fail(what);
      m[static_cast<std::size_t>(*i)] = true;
    }
    return m;
  }

  // Windowed faults: first / length / every, plus the fault's own keys.
  FaultWindow window(const toml::table& t, std::string_view where) const {
    FaultWindow w;
    w.first = integer(t, where, "first", 0, 0, 1'000'000);
    w.length = integer(t, where, "length", -1, -1, 1'000'000);
    w.every = integer(t, where, "every", 0, 0, 1'000'000);
    if (w.every > 0 && w.length >= w.every)
      fail(quoted_key(where, "length") + " must be shorter than " + quoted_key(where, "every"));
    return w;
  }
};

// The row label in tables and CSV files: short, and nothing a table, a CSV
// or a plot title could misread.
void check_name(const Reader& r, const std::string& name, bool from_file_stem) {
  const bool ok = !name.empty() && name.size() <= 64 && std::all_of(name.begin(), name.end(), [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' || c == '.';
  });
  if (!ok)
    r.fail(std::string(from_file_stem ? "the file name, used as 'name' when the key is absent," : "'name'") +
           " must be 1-64 letters, digits, '_', '-' or '.'");
}

void read_sensor_windows(const Reader& r, const toml::table& s, SensorFaults& f) {
  if (auto* t = r.table(s, "sensor", "blackout")) {
    r.only(*t, "sensor.blackout", {"first", "length", "every"});
    f.blackout = r.window(*t, "sensor.blackout");
  }
  if (auto* t = r.table(s, "sensor", "stuck")) {
    r.only(*t, "sensor.stuck", {"first", "length", "every", "channels"});
    f.stuck = r.window(*t, "sensor.stuck");
    f.stuck_channels = r.channels(*t, "sensor.stuck", f.stuck_channels);
  }
  if (auto* t = r.table(s, "sensor", "bias")) {
    r.only(*t, "sensor.bias", {"first", "length", "every", "value"});
    f.bias = r.window(*t, "sensor.bias");
    f.bias_value = r.vec4(*t, "sensor.bias", "value", f.bias_value, -kMaxBias, kMaxBias);
  }
  if (auto* t = r.table(s, "sensor", "drift")) {
    r.only(*t, "sensor.drift", {"first", "length", "every", "rate"});
    f.drift = r.window(*t, "sensor.drift");
    f.drift_rate = r.vec4(*t, "sensor.drift", "rate", f.drift_rate, -kMaxBias, kMaxBias);
  }
  if (auto* t = r.table(s, "sensor", "noise")) {
    r.only(*t, "sensor.noise", {"first", "length", "every", "sigma"});
    f.noise = r.window(*t, "sensor.noise");
    f.noise_sigma = r.vec4(*t, "sensor.noise", "sigma", f.noise_sigma, 0, kMaxSigma);
  }
  if (auto* t = r.table(s, "sensor", "non_finite")) {
    r.only(*t, "sensor.non_finite", {"first", "length", "every", "channels", "kind"});
    f.non_finite = r.window(*t, "sensor.non_finite");
    f.non_finite_channels = r.channels(*t, "sensor.non_finite", f.non_finite_channels);
    const std::string kind = r.text(*t, "sensor.non_finite", "kind", "nan");
    if (kind != "nan" && kind != "inf") r.fail("'sensor.non_finite.kind' must be \"nan\" or \"inf\"");
    f.non_finite_inf = kind == "inf";
  }
  if (auto* t = r.table(s, "sensor", "late")) {
    r.only(*t, "sensor.late", {"first", "length", "every", "delay"});
    f.late = r.window(*t, "sensor.late");
    f.late_delay = static_cast<int>(r.integer(*t, "sensor.late", "delay", 1, 1, 15));
  }
}

void read_sensor(const Reader& r, const toml::table& s, SensorFaults& f) {
  r.only(s, "sensor", {"dropout", "burst", "blackout", "stuck", "bias", "drift", "noise", "non_finite", "late"});
  if (auto* t = r.table(s, "sensor", "dropout")) {
    r.only(*t, "sensor.dropout", {"probability"});
    f.dropout_probability = r.number(*t, "sensor.dropout", "probability", 0, 0, 1);
  }
  if (auto* t = r.table(s, "sensor", "burst")) {
    r.only(*t, "sensor.burst", {"rate", "length"});
    f.burst_rate = r.number(*t, "sensor.burst", "rate", 0, 0, 1);
    f.burst_length = static_cast<int>(r.integer(*t, "sensor.burst", "length", 1, 1, 100'000));
  }
  read_sensor_windows(r, s, f);
}

void read_link(const Reader& r, const toml::table& s, LinkFaults& f) {
  r.only(s, "link", {"loss", "gilbert_elliott", "bit_flip", "duplicate", "reorder", "delay"});
  if (auto* t = r.table(s, "link", "loss")) {
    r.only(*t, "link.loss", {"probability"});
    f.loss_probability = r.number(*t, "link.loss", "probability", 0, 0, 1);
  }
  if (auto* t = r.table(s, "link", "gilbert_elliott")) {
    constexpr std::string_view ge = "link.gilbert_elliott";
    r.only(*t, ge, {"p_good_to_bad", "p_bad_to_good", "loss_good", "loss_bad"});
    f.gilbert_elliott = true;
    f.ge_p_good_to_bad = r.number(*t, ge, "p_good_to_bad", 0, 0, 1);
    f.ge_p_bad_to_good = r.number(*t, ge, "p_bad_to_good", 1, 0, 1);
    f.ge_loss_good = r.number(*t, ge, "loss_good", 0, 0, 1);
    f.ge_loss_bad = r.number(*t, ge, "loss_bad", 1, 0, 1);
  }
  if (auto* t = r.table(s, "link", "bit_flip")) {
    r.only(*t, "link.bit_flip", {"probability", "bits"});
    f.bit_flip_probability = r.number(*t, "link.bit_flip", "probability", 0, 0, 1);
    f.bit_flips = static_cast<int>(r.integer(*t, "link.bit_flip", "bits", 1, 1, 32));
  }
  if (auto* t = r.table(s, "link", "duplicate")) {
    r.only(*t, "link.duplicate", {"probability"});
    f.duplicate_probability = r.number(*t, "link.duplicate", "probability", 0, 0, 1);
  }
  if (auto* t = r.table(s, "link", "reorder")) {
    r.only(*t, "link.reorder", {"probability"});
    f.reorder_probability = r.number(*t, "link.reorder", "probability", 0, 0, 1);
  }
  if (auto* t = r.table(s, "link", "delay")) {
    r.only(*t, "link.delay", {"periods"});
    // At most the staleness limit `sensor.late` allows too (docs/scenarios.md).
    f.delay_periods = static_cast<int>(r.integer(*t, "link.delay", "periods", 1, 1, 15));
  }
}

toml::table parse_file(Reader& r, const std::string& path) {
  try {
    return imb::toml_file::parse_ascii(path);
  } catch (const toml::parse_error& e) {
    const auto line = e.source().begin.line;  // 0: the file could not be read
    r.fail((line ? "line " + std::to_string(line) + ": " : std::string()) + "TOML parse error: " +
           std::string(e.description()));
  }
  return {};
}

}  // namespace

Scenario load_scenario(const std::string& path) {
  Reader r{path};
  const toml::table root = parse_file(r, path);
  if (root.empty()) r.fail("the file is empty: a scenario needs at least a 'name' (nominal.toml is the no-fault case)");
  r.only(root, "", {"name", "description", "sensor", "link", "actuator"});
  Scenario s;
  s.source = path;
  const bool named = root.get("name") != nullptr;
  s.name = r.text(root, "", "name", std::filesystem::path(path).stem().string());
  check_name(r, s.name, !named);
  s.description = r.text(root, "", "description", std::string{});
  if (auto* t = r.table(root, "", "sensor")) read_sensor(r, *t, s.sensor);
  if (auto* t = r.table(root, "", "link")) read_link(r, *t, s.link);
  if (auto* t = r.table(root, "", "actuator")) {
    r.only(*t, "actuator", {"loss"});
    if (auto* l = r.table(*t, "actuator", "loss")) {
      r.only(*l, "actuator.loss", {"probability"});
      s.actuator.loss_probability = r.number(*l, "actuator.loss", "probability", 0, 0, 1);
    }
  }
  return s;
}

std::vector<std::string> load_scenario_set(const std::string& path) {
  Reader r{path};
  const toml::table root = parse_file(r, path);
  r.only(root, "", {"scenarios", "description"});
  const toml::array* list = root["scenarios"].as_array();
  if (list == nullptr || list->empty()) r.fail("'scenarios' must be a non-empty array of file names");
  const std::filesystem::path dir = std::filesystem::path(path).parent_path();
  std::vector<std::string> out;
  for (const auto& e : *list) {
    std::optional<std::string> f = e.value_exact<std::string>();
    if (!f) r.fail("'scenarios' must hold file names");
    out.push_back((dir / *f).string());
  }
  return out;
}

}  // namespace imb::fault
