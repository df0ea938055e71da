#include "tools/train/config_request.hpp"

#include <stdexcept>
#include <utility>

#include "tools/common/cli_error.hpp"
#include "tools/plants/plant_dispatch.hpp"

namespace imb::train {

namespace {

// The plant the command line asks for: --plant, else the last --set plant.id.
std::optional<std::string> requested_plant(const ConfigRequest& r) {
  std::optional<std::string> plant = r.plant;
  if (plant) return plant;
  for (const auto& s : r.sets) {
    const auto eq = s.find('=');
    if (eq != std::string::npos && s.substr(0, eq) == "plant.id") {
      TrainConfig probe;
      try {
        set_config_value(probe, "plant.id", s.substr(eq + 1));
      } catch (const std::invalid_argument& e) {
        throw cli::UsageError(e.what());
      }
      plant = probe.plant.id;
    }
  }
  return plant;
}

}  // namespace

// The plant decides the defaults (its channels size obs.scale, ...), so it is
// settled first: the command line's (--plant, --set plant.id), else the
// file's plant.id, else the default plant. A file for another plant than the
// command line names is refused.
ResolvedConfig resolve_request(const ConfigRequest& r) {
  const std::optional<std::string> plant = requested_plant(r);
  if (plant) plants::known_plant(*plant, r.plant ? "--plant" : "--set plant.id");
  TrainConfig cfg = plant ? TrainConfig(*plant) : TrainConfig();
  if (!r.config_file.empty()) cli::naming_file(r.config_file, [&] { load_config_file(cfg, r.config_file); });
  if (plant && cfg.plant.id != *plant)
    throw cli::UsageError(std::string(r.plant ? "--plant " : "--set plant.id=") + *plant + ": the config file " +
                          quoted_text(r.config_file) + " is for plant " + quoted_text(cfg.plant.id));
  const TrainConfig from_file = cfg;
  try {
    for (const auto& s : r.sets) {
      const auto eq = s.find('=');
      if (eq == std::string::npos || eq == 0)
        throw std::invalid_argument("--set expects key=value, got " + quoted_text(s));
      set_config_value(cfg, s.substr(0, eq), s.substr(eq + 1));
    }
    if (r.variant) cfg.variant = *r.variant;
    if (r.seed) cfg.seed = *r.seed;
    if (r.episodes) cfg.episodes = *r.episodes;
    if (r.max_minutes) cfg.max_minutes = *r.max_minutes;
    if (r.threads) cfg.threads = *r.threads;
    validate_config(cfg);  // also what only the export at the end of the run would find
    return ResolvedConfig(std::move(cfg));
  } catch (const std::invalid_argument& e) {
    // Refused: the file is to blame if it is invalid on its own (checked
    // only on this path), else the command line.
    if (!r.config_file.empty()) cli::naming_file(r.config_file, [&] { validate_config(from_file); });
    throw cli::UsageError(e.what());
  }
}

}  // namespace imb::train
