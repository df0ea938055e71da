// TOML → Scenario, by the key table (scenario_keys.hpp). Unknown tables or
// keys are errors: a typo in a scenario must not silently run the nominal case.
#include "targets/fault_host/scenario.hpp"

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <initializer_list>
#include <stdexcept>
#include <string_view>
#include <type_traits>
#include <toml++/toml.h>

#include "targets/fault_host/fault_flags.hpp"
#include "targets/fault_host/scenario_keys.hpp"
#include "tools/common/number_parse.hpp"
#include "tools/common/toml_file.hpp"

namespace imb::fault {
namespace {

// Every message names the file and the dotted key ("sensor.noise.sigma").
struct Reader {
  std::string file;

  [[noreturn]] void fail(const std::string& what) const { throw std::runtime_error(file + ": " + what); }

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

  template <class Keys>
  void only(const toml::table& t, std::string_view where, const Keys& keys) const {
    for (const auto& [k, v] : t) {
      bool known = false;
      for (std::string_view allowed : keys) known = known || k.str() == allowed;
      if (!known)
        fail("unknown key " + quoted_key(where, k.str()) +
             (where.empty() && k.str() == "steps"
                  ? ": the episode length is the campaign's --steps, not part of a scenario"
                  : ""));
    }
  }
  void only(const toml::table& t, std::string_view where, std::initializer_list<std::string_view> keys) const {
    only<std::initializer_list<std::string_view>>(t, where, keys);
  }

  const toml::table* table(const toml::table& t, std::string_view where, std::string_view key) const {
    const toml::node* n = t.get(key);
    if (n == nullptr) return nullptr;
    if (!n->is_table()) fail(quoted_key(where, key) + " must be a table");
    return n->as_table();
  }

  std::string text(const toml::table& t, std::string_view where, std::string_view key, std::string def) const {
    const toml::node* n = t.get(key);
    if (n == nullptr) return def;
    const std::optional<std::string> v = n->value_exact<std::string>();
    if (!v) fail(quoted_key(where, key) + " must be a string");
    return *v;
  }
};

// A value in [lo, hi] by the one numeric checker (tools/common/number_parse.hpp);
// empty when there is none (not a number, NaN) or it is outside; the caller's
// error names the file and the key.
template <class T>
std::optional<T> in_range(std::optional<T> v, T lo, T hi) {
  if (!v) return std::nullopt;
  try {
    if constexpr (std::is_floating_point_v<T>) return imb::number::real_in_range<T>(*v, "", "", lo, hi);
    else return imb::number::integer_in_range<T>(*v, "", lo, hi);
  } catch (const std::invalid_argument&) {
    return std::nullopt;
  }
}

std::string joined(const ChannelNames& names) {
  std::string s;
  for (const auto& n : names) s += (s.empty() ? "" : ", ") + n;
  return s;
}

}  // namespace

// One fault's table: its keys by type, every error naming the file and the
// dotted key, and per-channel keys sized and named by the plant's channels.
class KeyReader {
 public:
  KeyReader(const Reader& r, const toml::table& t, std::string where, const ChannelNames& channels)
      : r_(r), t_(t), where_(std::move(where)), channels_(channels) {}

  [[noreturn]] void fail(const std::string& what) const { r_.fail(what); }
  std::string quoted(std::string_view key) const { return Reader::quoted_key(where_, key); }

  // A finite number in [lo, hi].
  double number(std::string_view key, double def, double lo, double hi) const {
    const toml::node* n = t_.get(key);
    if (n == nullptr) return def;
    if (const auto v = in_range(toml_file::finite_number(*n), lo, hi)) return *v;
    fail(quoted(key) + " must be a number in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
  }

  std::int64_t integer(std::string_view key, std::int64_t def, std::int64_t lo, std::int64_t hi) const {
    const toml::node* n = t_.get(key);
    if (n == nullptr) return def;
    if (const auto v = in_range(toml_file::exact_integer(*n), lo, hi)) return *v;
    fail(quoted(key) + " must be an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
  }

  std::string text(std::string_view key, std::string def) const { return r_.text(t_, where_, key, std::move(def)); }

  // One number per channel, each in [lo, hi]: an array in the channels'
  // order, or a table of channel names (a channel left out is 0).
  ChannelValues per_channel(std::string_view key, double lo, double hi) const {
    const toml::node* n = t_.get(key);
    if (n == nullptr) return {};
    const std::size_t dim = channels_.size();
    const std::string what = quoted(key) + " must be an array of " + std::to_string(dim) + " numbers [" +
                             joined(channels_) + "] or a table of those channel names (e.g. { " + channels_.back() +
                             " = 0.1 }), each in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]";
    ChannelValues out(dim, 0.0);
    if (const toml::array* a = n->as_array()) {
      if (a->size() != dim) fail(what + "; it has " + std::to_string(a->size()));
      for (std::size_t i = 0; i < dim; ++i) {
        const auto v = in_range(toml_file::finite_number(*a->get(i)), lo, hi);
        if (!v) fail(what);
        out[i] = *v;
      }
    } else if (const toml::table* t = n->as_table()) {
      for (const auto& [k, v] : *t) {
        const std::size_t i = channel_index(k.str(), key);
        const auto x = in_range(toml_file::finite_number(v), lo, hi);
        if (!x) fail(what);
        out[i] = *x;
      }
    } else {
      fail(what);
    }
    return out;
  }

  // A non-empty list of channels, by index or by name.
  ChannelMask channel_list(std::string_view key) const {
    const toml::node* n = t_.get(key);
    if (n == nullptr) return {};
    const std::string what = quoted(key) + " must be a non-empty array of channel indices 0.." +
                             std::to_string(channels_.size() - 1) + " or names (" + joined(channels_) + ")";
    const toml::array* a = n->as_array();
    if (a == nullptr || a->empty()) fail(what);
    ChannelMask m(channels_.size(), false);
    for (const auto& e : *a) {
      if (const std::optional<std::string> name = e.value_exact<std::string>()) {
        m[channel_index(*name, key)] = true;
        continue;
      }
      const std::optional<std::int64_t> i = e.value_exact<std::int64_t>();
      if (!i || *i < 0 || *i >= static_cast<std::int64_t>(channels_.size())) fail(what);
      m[static_cast<std::size_t>(*i)] = true;
    }
    return m;
  }

  // The window keys first / length / every.
  FaultWindow window() const {
    FaultWindow w;
    w.first = integer("first", 0, 0, 1'000'000);
    w.length = integer("length", -1, -1, 1'000'000);
    w.every = integer("every", 0, 0, 1'000'000);
    if (w.every > 0 && w.length >= w.every) fail(quoted("length") + " must be shorter than " + quoted("every"));
    return w;
  }

 private:
  std::size_t channel_index(std::string_view name, std::string_view key) const {
    for (std::size_t i = 0; i < channels_.size(); ++i)
      if (channels_[i] == name) return i;
    fail(quoted(key) + ": no channel '" + std::string(name) + "'; this plant's channels are " + joined(channels_));
  }

  const Reader& r_;
  const toml::table& t_;
  std::string where_;
  const ChannelNames& channels_;
};

namespace {

constexpr double kMaxBias = 1000;   // |bias| per channel, SI units: finite and far inside float
constexpr double kMaxSigma = 1000;  // noise σ per channel

using K = const KeyReader&;
using S = Scenario&;

const std::vector<ScenarioKey>& key_table() {
  static const std::vector<ScenarioKey> rows = {
      {"sensor", "dropout", false, {"probability"}, "`probability` ∈ [0,1]", "each sample independently not sent",
       kDropout, [](K k, S s) { s.sensor.dropout_probability = k.number("probability", 0, 0, 1); }},
      {"sensor", "burst", false, {"rate", "length"}, "`rate` ∈ [0,1], `length` ≥ 1",
       "with probability `rate` per step (when not already in a burst), a burst of `length` missing samples starts",
       kBurst,
       [](K k, S s) {
         s.sensor.burst_rate = k.number("rate", 0, 0, 1);
         s.sensor.burst_length = static_cast<int>(k.integer("length", 1, 1, 100'000));
       }},
      {"sensor", "blackout", true, {}, "window", "no sample at all while active", kBlackout,
       [](K k, S s) { s.sensor.blackout = k.window(); }},
      {"sensor", "stuck", true, {"channels"}, "window, `channels`",
       "the listed channels repeat the value they had when the window opened", kStuck,
       [](K k, S s) {
         s.sensor.stuck = k.window();
         s.sensor.stuck_channels = k.channel_list("channels");
       }},
      {"sensor", "bias", true, {"value"}, "window, `value`: per channel, each in [−1000, 1000]", "added to the sample",
       kBias,
       [](K k, S s) {
         s.sensor.bias = k.window();
         s.sensor.bias_value = k.per_channel("value", -kMaxBias, kMaxBias);
       }},
      {"sensor", "drift", true, {"rate"}, "window, `rate`: per channel and step, each in [−1000, 1000]",
       "a bias growing by `rate` each step since the window (this repetition of it) opened", kBias,
       [](K k, S s) {
         s.sensor.drift = k.window();
         s.sensor.drift_rate = k.per_channel("rate", -kMaxBias, kMaxBias);
       }},
      {"sensor", "noise", true, {"sigma"}, "window, `sigma`: per channel, each in [0, 1000]",
       "zero-mean Gaussian noise added", kNoise,
       [](K k, S s) {
         s.sensor.noise = k.window();
         s.sensor.noise_sigma = k.per_channel("sigma", 0, kMaxSigma);
       }},
      {"sensor", "non_finite", true, {"channels", "kind"}, "window, `channels`, `kind` = \"nan\" \\| \"inf\"",
       "the listed channels read NaN (or +Inf)", kNonFinite,
       [](K k, S s) {
         s.sensor.non_finite = k.window();
         s.sensor.non_finite_channels = k.channel_list("channels");
         const std::string kind = k.text("kind", "nan");
         if (kind != "nan" && kind != "inf") k.fail(k.quoted("kind") + " must be \"nan\" or \"inf\"");
         s.sensor.non_finite_inf = kind == "inf";
       }},
      {"sensor", "late", true, {"delay"}, "window, `delay` (1…15 steps)",
       "the delivered sample is `delay` periods old and carries its original time stamp", kLate,
       [](K k, S s) {
         s.sensor.late = k.window();
         s.sensor.late_delay = static_cast<int>(k.integer("delay", 1, 1, 15));
       }},
      {"link", "loss", false, {"probability"}, "`probability`", "Bernoulli frame loss", kFrameLost,
       [](K k, S s) { s.link.loss_probability = k.number("probability", 0, 0, 1); }},
      {"link", "gilbert_elliott", false, {"p_good_to_bad", "p_bad_to_good", "loss_good", "loss_bad"},
       "`p_good_to_bad`, `p_bad_to_good`, `loss_good`, `loss_bad`",
       "two-state burst loss: the channel state changes once per step with these probabilities; a frame is lost "
       "with the current state's loss probability. Stationary loss = π_bad·loss_bad + π_good·loss_good with "
       "π_bad = p_gb/(p_gb+p_bg); mean bad sojourn 1/p_bg steps",
       kFrameLost,
       [](K k, S s) {
         s.link.gilbert_elliott = true;
         s.link.ge_p_good_to_bad = k.number("p_good_to_bad", 0, 0, 1);
         s.link.ge_p_bad_to_good = k.number("p_bad_to_good", 1, 0, 1);
         s.link.ge_loss_good = k.number("loss_good", 0, 0, 1);
         s.link.ge_loss_bad = k.number("loss_bad", 1, 0, 1);
       }},
      {"link", "bit_flip", false, {"probability", "bits"}, "`probability`, `bits` (1…32)",
       "the encoded frame, delimiters included, gets `bits` random bit flips (the receiver's framing and CRC must "
       "catch them; a flipped closing delimiter is noticed when the next frame begins)",
       kBitFlip,
       [](K k, S s) {
         s.link.bit_flip_probability = k.number("probability", 0, 0, 1);
         s.link.bit_flips = static_cast<int>(k.integer("bits", 1, 1, 32));
       }},
      {"link", "duplicate", false, {"probability"}, "`probability`", "the frame arrives twice", kDuplicate,
       [](K k, S s) { s.link.duplicate_probability = k.number("probability", 0, 0, 1); }},
      {"link", "reorder", false, {"probability"}, "`probability`",
       "the frame is held back and arrives after the next one (the receiver drops it as out of order)", kReorder,
       [](K k, S s) { s.link.reorder_probability = k.number("probability", 0, 0, 1); }},
      // At most the staleness limit `sensor.late` allows too (docs/scenarios.md).
      {"link", "delay", false, {"periods"}, "`periods` (1…15)",
       "constant latency: every frame arrives `periods` periods after it was sent (after the faults above), "
       "carrying its original time stamp. Not counted as an injected fault (it is latency). With the default "
       "validator (`max_age_ticks` 1.5 periods) only `periods = 1` is within the staleness limit; longer delays "
       "are rejected as `stale`. Under `imb hil` it acts on the sensor frames only (a late command would miss "
       "its period)",
       0, [](K k, S s) { s.link.delay_periods = static_cast<int>(k.integer("periods", 1, 1, 15)); }},
      {"actuator", "loss", false, {"probability"}, "`probability`",
       "the command never reaches the actuator, which keeps applying the previous command; the runtime sees no "
       "acknowledgement",
       kActuatorLost, [](K k, S s) { s.actuator.loss_probability = k.number("probability", 0, 0, 1); }},
  };
  return rows;
}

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

// One top-level section ([sensor], [link], [actuator]): its fault tables, by the key table.
void read_section(const Reader& r, const toml::table& root, std::string_view section, const ChannelNames& channels,
                  Scenario& s) {
  const toml::table* t = r.table(root, "", section);
  if (t == nullptr) return;
  std::vector<std::string_view> names;
  for (const ScenarioKey& row : key_table())
    if (row.section == section) names.push_back(row.name);
  r.only(*t, section, names);
  for (const ScenarioKey& row : key_table()) {
    if (row.section != section) continue;
    const toml::table* f = r.table(*t, section, row.name);
    if (f == nullptr) continue;
    const std::string where = std::string(section) + "." + std::string(row.name);
    std::vector<std::string_view> keys = row.keys;
    if (row.windowed) keys.insert(keys.begin(), {"first", "length", "every"});
    r.only(*f, where, keys);
    row.parse(KeyReader(r, *f, where, channels), s);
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

std::span<const ScenarioKey> scenario_keys() { return key_table(); }

std::string scenario_key_docs(std::string_view section) {
  std::string md = "| table | keys | effect |\n|---|---|---|\n";
  for (const ScenarioKey& row : key_table()) {
    if (row.section != section) continue;
    md += "| `[" + std::string(row.section) + "." + std::string(row.name) + "]` | " + std::string(row.keys_doc) +
          " | " + std::string(row.effect) + " |\n";
  }
  return md;
}

std::uint32_t fault_mask(std::string_view section) {
  std::uint32_t m = 0;
  for (const ScenarioKey& row : key_table())
    if (row.section == section) m |= row.bit;
  return m;
}

Scenario load_scenario(const std::string& path, const ChannelNames& channels) {
  Reader r{path};
  if (channels.empty()) r.fail("no plant channels to read the scenario for");
  const toml::table root = parse_file(r, path);
  if (root.empty()) r.fail("the file is empty: a scenario needs at least a 'name' (nominal.toml is the no-fault case)");
  r.only(root, "", {"name", "description", "sensor", "link", "actuator"});
  Scenario s;
  s.source = path;
  const bool named = root.get("name") != nullptr;
  s.name = r.text(root, "", "name", std::filesystem::path(path).stem().string());
  check_name(r, s.name, !named);
  s.description = r.text(root, "", "description", std::string{});
  for (std::string_view section : {"sensor", "link", "actuator"}) read_section(r, root, section, channels, s);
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

void require_sized_for(const Scenario& s, const ChannelNames& channels) {
  const auto check = [&](std::size_t size, const char* key) {
    if (size != 0 && size != channels.size())
      throw std::runtime_error((s.source.empty() ? "scenario " + s.name : s.source) + ": '" + key + "' has " +
                               std::to_string(size) + " channels; this plant has " + std::to_string(channels.size()) +
                               " (" + joined(channels) + ")");
  };
  check(s.sensor.stuck_channels.size(), "sensor.stuck.channels");
  check(s.sensor.bias_value.size(), "sensor.bias.value");
  check(s.sensor.noise_sigma.size(), "sensor.noise.sigma");
  check(s.sensor.non_finite_channels.size(), "sensor.non_finite.channels");
}

void require_sized_for(const SensorFaults& f, std::size_t channels) {
  Scenario s;
  s.name = "(sensor faults)";
  s.sensor = f;
  require_sized_for(s, ChannelNames(channels, "?"));
}

}  // namespace imb::fault
