#pragma once
// What a command line asks of the trainer (a TOML file, --set overrides and
// the flags), resolved into one validated configuration. `imb train` runs it;
// `imb sweep` resolves every variant's before it starts a run, so a typo fails
// the sweep at once instead of as its runs.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "tools/train/train_config.hpp"

namespace imb::train {

struct ConfigRequest {
  std::string config_file;        // empty: the defaults
  std::vector<std::string> sets;  // "key=value", applied in order after the file
  std::optional<std::string> variant;
  std::optional<std::int64_t> seed;
  std::optional<int> episodes;
  std::optional<double> max_minutes;
  std::optional<std::string> plant;  // --plant: the plant whose defaults the run starts from
  std::optional<int> threads;
};

// The file's values first (a bad file is a refused input naming it, exit 1),
// then the --set values and the flags (a bad one is a cli::UsageError, exit 2).
ResolvedConfig resolve_request(const ConfigRequest& request);

}  // namespace imb::train
