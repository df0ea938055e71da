// TOML → Scenario. Unknown tables or keys are errors: a typo in a scenario
// must not silently run the nominal case.
#include "targets/fault_host/scenario.hpp"

#include <filesystem>
#include <initializer_list>
#include <stdexcept>
#include <string_view>
#include <toml++/toml.h>

namespace imb::fault {
namespace {

struct Reader {
  std::string file;

  [[noreturn]] void fail(const std::string& what) const {
    throw std::runtime_error(file + ": " + what);
  }

  void only(const toml::table& t, const std::string& where, std::initializer_list<std::string_view> keys) const {
    for (const auto& [k, v] : t) {
      bool known = false;
      for (auto allowed : keys) known = known || k.str() == allowed;
      if (!known) fail("unknown key '" + std::string(k.str()) + "' in " + where);
    }
  }

  const toml::table* table(const toml::table& t, std::string_view key) const {
    const toml::node* n = t.get(key);
    if (n == nullptr) return nullptr;
    if (!n->is_table()) fail("'" + std::string(key) + "' must be a table");
    return n->as_table();
  }

  double number(const toml::table& t, std::string_view key, double def, double lo, double hi) const {
    const toml::node* n = t.get(key);
    if (n == nullptr) return def;
    std::optional<double> v = n->value<double>();
    if (!v) fail("'" + std::string(key) + "' must be a number");
    if (*v < lo || *v > hi)
      fail("'" + std::string(key) + "' = " + std::to_string(*v) + " is outside [" + std::to_string(lo) + ", " +
           std::to_string(hi) + "]");
    return *v;
  }

  std::int64_t integer(const toml::table& t, std::string_view key, std::int64_t def, std::int64_t lo,
                       std::int64_t hi) const {
    const toml::node* n = t.get(key);
    if (n == nullptr) return def;
    std::optional<std::int64_t> v = n->value_exact<std::int64_t>();
    if (!v) fail("'" + std::string(key) + "' must be an integer");
    if (*v < lo || *v > hi) fail("'" + std::string(key) + "' = " + std::to_string(*v) + " is out of range");
    return *v;
  }

  Vec4 vec4(const toml::table& t, std::string_view key, Vec4 def) const {
    const toml::node* n = t.get(key);
    if (n == nullptr) return def;
    const toml::array* a = n->as_array();
    if (a == nullptr || a->size() != 4) fail("'" + std::string(key) + "' must be an array of 4 numbers");
    Vec4 out{};
    for (std::size_t i = 0; i < 4; ++i) {
      std::optional<double> v = a->get(i)->value<double>();
      if (!v) fail("'" + std::string(key) + "' must be an array of 4 numbers");
      out[i] = *v;
    }
    return out;
  }

  ChannelMask channels(const toml::table& t, ChannelMask def) const {
    const toml::node* n = t.get("channels");
    if (n == nullptr) return def;
    const toml::array* a = n->as_array();
    if (a == nullptr || a->empty()) fail("'channels' must be a non-empty array of indices 0..3");
    ChannelMask m{false, false, false, false};
    for (const auto& e : *a) {
      std::optional<std::int64_t> i = e.value_exact<std::int64_t>();
      if (!i || *i < 0 || *i > 3) fail("'channels' must hold indices 0..3 (x, x_dot, theta, theta_dot)");
      m[static_cast<std::size_t>(*i)] = true;
    }
    return m;
  }

  // Windowed faults: first / length / every, plus the fault's own keys.
  FaultWindow window(const toml::table& t) const {
    FaultWindow w;
    w.first = integer(t, "first", 0, 0, 1'000'000);
    w.length = integer(t, "length", -1, -1, 1'000'000);
    w.every = integer(t, "every", 0, 0, 1'000'000);
    if (w.every > 0 && w.length >= w.every) fail("window 'length' must be shorter than 'every'");
    return w;
  }
};

void read_sensor(const Reader& r, const toml::table& s, SensorFaults& f) {
  r.only(s, "[sensor]", {"dropout", "burst", "blackout", "stuck", "bias", "noise", "non_finite", "late"});
  if (auto* t = r.table(s, "dropout")) {
    r.only(*t, "[sensor.dropout]", {"probability"});
    f.dropout_probability = r.number(*t, "probability", 0, 0, 1);
  }
  if (auto* t = r.table(s, "burst")) {
    r.only(*t, "[sensor.burst]", {"rate", "length"});
    f.burst_rate = r.number(*t, "rate", 0, 0, 1);
    f.burst_length = static_cast<int>(r.integer(*t, "length", 1, 1, 100'000));
  }
  if (auto* t = r.table(s, "blackout")) {
    r.only(*t, "[sensor.blackout]", {"first", "length", "every"});
    f.blackout = r.window(*t);
  }
  if (auto* t = r.table(s, "stuck")) {
    r.only(*t, "[sensor.stuck]", {"first", "length", "every", "channels"});
    f.stuck = r.window(*t);
    f.stuck_channels = r.channels(*t, f.stuck_channels);
  }
  if (auto* t = r.table(s, "bias")) {
    r.only(*t, "[sensor.bias]", {"first", "length", "every", "value"});
    f.bias = r.window(*t);
    f.bias_value = r.vec4(*t, "value", f.bias_value);
  }
  if (auto* t = r.table(s, "noise")) {
    r.only(*t, "[sensor.noise]", {"first", "length", "every", "sigma"});
    f.noise = r.window(*t);
    f.noise_sigma = r.vec4(*t, "sigma", f.noise_sigma);
  }
  if (auto* t = r.table(s, "non_finite")) {
    r.only(*t, "[sensor.non_finite]", {"first", "length", "every", "channels", "kind"});
    f.non_finite = r.window(*t);
    f.non_finite_channels = r.channels(*t, f.non_finite_channels);
    const std::string kind = t->get("kind") ? t->get("kind")->value_or(std::string{}) : "nan";
    if (kind != "nan" && kind != "inf") r.fail("[sensor.non_finite] kind must be \"nan\" or \"inf\"");
    f.non_finite_inf = kind == "inf";
  }
  if (auto* t = r.table(s, "late")) {
    r.only(*t, "[sensor.late]", {"first", "length", "every", "delay"});
    f.late = r.window(*t);
    f.late_delay = static_cast<int>(r.integer(*t, "delay", 1, 1, 15));
  }
}

void read_link(const Reader& r, const toml::table& s, LinkFaults& f) {
  r.only(s, "[link]", {"loss", "gilbert_elliott", "bit_flip", "duplicate", "reorder"});
  if (auto* t = r.table(s, "loss")) {
    r.only(*t, "[link.loss]", {"probability"});
    f.loss_probability = r.number(*t, "probability", 0, 0, 1);
  }
  if (auto* t = r.table(s, "gilbert_elliott")) {
    r.only(*t, "[link.gilbert_elliott]", {"p_good_to_bad", "p_bad_to_good", "loss_good", "loss_bad"});
    f.gilbert_elliott = true;
    f.ge_p_good_to_bad = r.number(*t, "p_good_to_bad", 0, 0, 1);
    f.ge_p_bad_to_good = r.number(*t, "p_bad_to_good", 1, 0, 1);
    f.ge_loss_good = r.number(*t, "loss_good", 0, 0, 1);
    f.ge_loss_bad = r.number(*t, "loss_bad", 1, 0, 1);
  }
  if (auto* t = r.table(s, "bit_flip")) {
    r.only(*t, "[link.bit_flip]", {"probability", "bits"});
    f.bit_flip_probability = r.number(*t, "probability", 0, 0, 1);
    f.bit_flips = static_cast<int>(r.integer(*t, "bits", 1, 1, 32));
  }
  if (auto* t = r.table(s, "duplicate")) {
    r.only(*t, "[link.duplicate]", {"probability"});
    f.duplicate_probability = r.number(*t, "probability", 0, 0, 1);
  }
  if (auto* t = r.table(s, "reorder")) {
    r.only(*t, "[link.reorder]", {"probability"});
    f.reorder_probability = r.number(*t, "probability", 0, 0, 1);
  }
}

toml::table parse_file(Reader& r, const std::string& path) {
  try {
    return toml::parse_file(path);
  } catch (const toml::parse_error& e) {
    r.fail(std::string("TOML parse error: ") + std::string(e.description()));
  }
  return {};
}

}  // namespace

Scenario load_scenario(const std::string& path) {
  Reader r{path};
  const toml::table root = parse_file(r, path);
  r.only(root, "the file", {"name", "description", "steps", "sensor", "link", "actuator"});
  Scenario s;
  s.source = path;
  s.name = root["name"].value_or(std::filesystem::path(path).stem().string());
  s.description = root["description"].value_or(std::string{});
  s.steps = static_cast<int>(r.integer(root, "steps", 2000, 1, 1'000'000));
  if (auto* t = r.table(root, "sensor")) read_sensor(r, *t, s.sensor);
  if (auto* t = r.table(root, "link")) read_link(r, *t, s.link);
  if (auto* t = r.table(root, "actuator")) {
    r.only(*t, "[actuator]", {"loss"});
    if (auto* l = r.table(*t, "loss")) {
      r.only(*l, "[actuator.loss]", {"probability"});
      s.actuator.loss_probability = r.number(*l, "probability", 0, 0, 1);
    }
  }
  return s;
}

std::vector<std::string> load_scenario_set(const std::string& path) {
  Reader r{path};
  const toml::table root = parse_file(r, path);
  r.only(root, "the set file", {"scenarios", "description"});
  const toml::array* list = root["scenarios"].as_array();
  if (list == nullptr || list->empty()) r.fail("'scenarios' must be a non-empty array of file names");
  const std::filesystem::path dir = std::filesystem::path(path).parent_path();
  std::vector<std::string> out;
  for (const auto& e : *list) {
    std::optional<std::string> f = e.value<std::string>();
    if (!f) r.fail("'scenarios' must hold file names");
    out.push_back((dir / *f).string());
  }
  return out;
}

}  // namespace imb::fault
