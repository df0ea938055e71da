#include "tools/blob/import_normalisation.hpp"

#include <cmath>
#include <optional>
#include <stdexcept>
#include <string>

#include "tools/common/quoted_text.hpp"
#include "tools/common/toml_file.hpp"

namespace imb {
namespace {

struct Step {
  const char* key;
  bool input;  // input_* (one per input) or output_* (one per output)
  bool scale;  // a scale must be non-zero
  std::vector<float> HostNetwork::*field;
};
constexpr Step kSteps[] = {{"input_offset", true, false, &HostNetwork::input_offset},
                           {"input_scale", true, true, &HostNetwork::input_scale},
                           {"output_scale", false, true, &HostNetwork::output_scale},
                           {"output_offset", false, false, &HostNetwork::output_offset}};

[[noreturn]] void refuse(const std::string& path, const toml::node& at, const std::string& key, const std::string& what) {
  throw std::runtime_error(path + " " + toml_file::line_prefix(at.source()) + key + ": " + what);
}

// The step is the identity (offset 0 or scale 1 on every channel) in the model as imported.
bool identity(const std::vector<float>& v, bool scale) {
  for (float x : v)
    if (x != (scale ? 1.0f : 0.0f)) return false;
  return true;
}

void apply_step(const std::string& path, const std::string& role, const Step& step, const toml::node& node,
                HostNetwork& net) {
  const std::string key = role + "." + step.key;
  const toml::array* values = node.as_array();
  if (values == nullptr) refuse(path, node, key, "expected an array of numbers, one per channel");
  const int channels = step.input ? net.input_dim() : net.output_dim();
  if (static_cast<int>(values->size()) != channels)
    refuse(path, node, key,
           std::to_string(values->size()) + " values, the " + role + " has " + std::to_string(channels) +
               (step.input ? " inputs" : " outputs"));
  std::vector<float>& field = net.*step.field;
  if (!identity(field, step.scale))
    refuse(path, node, key, "the " + role + "'s model already has this step (one source for it: the model or the file)");
  for (std::size_t i = 0; i < values->size(); ++i) {
    const toml::node& v = *values->get(i);
    const std::optional<double> x = toml_file::finite_number(v);
    const std::string at = key + "[" + std::to_string(i) + "]";
    if (!x || !std::isfinite(static_cast<float>(*x)))
      refuse(path, v, at, "expected a finite number in the range of a float");
    if (step.scale && static_cast<float>(*x) == 0.0f) refuse(path, v, at, "a scale must not be 0");
    field[i] = static_cast<float>(*x);
  }
}

}  // namespace

void apply_normalisation_toml(const std::string& path, std::vector<HostNetwork>& networks) {
  const toml::table root = toml_file::parse_strict(path);
  for (const auto& [name, node] : root) {
    const std::string role(name.str());
    HostNetwork* net = nullptr;
    for (HostNetwork& n : networks)
      if (role == imbrt::to_string(n.role)) net = &n;
    if (net == nullptr) {
      const bool known = role == "actor" || role == "ve" || role == "fallback";
      refuse(path, node, role,
             known ? "no " + role + " model was imported" : "unknown table " + quoted_text(role) + " (actor, ve, fallback)");
    }
    const toml::table* table = node.as_table();
    if (table == nullptr) refuse(path, node, role, "expected a table [" + role + "]");
    if (const auto key = toml_file::unknown_key(*table, {"input_offset", "input_scale", "output_scale", "output_offset"}))
      refuse(path, *table->get(*key), role + "." + *key,
             "unknown key (input_offset, input_scale, output_scale, output_offset)");
    for (const Step& step : kSteps)
      if (const toml::node* v = table->get(step.key)) apply_step(path, role, step, *v, *net);
  }
}

}  // namespace imb
