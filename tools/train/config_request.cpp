#include "tools/train/config_request.hpp"

#include <stdexcept>
#include <utility>

#include "tools/common/cli_error.hpp"

namespace imb::train {

ResolvedConfig resolve_request(const ConfigRequest& r) {
  TrainConfig cfg;
  if (!r.config_file.empty()) cli::naming_file(r.config_file, [&] { load_config_file(cfg, r.config_file); });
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
