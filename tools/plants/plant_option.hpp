#pragma once
// `--plant NAME` for every command that runs a plant: one option text, one
// check (an unknown name is a usage error, exit 2, naming the known plants).
#include <string>

#include <CLI/CLI.hpp>

#include "tools/common/cli_error.hpp"
#include "tools/plants/plant_dispatch.hpp"

namespace imb::plants {

inline CLI::Option* add_plant_option(CLI::App& cmd, std::string& plant) {
  return cmd.add_option("--plant", plant,
                        "Plant: " + plant_id_list() + " (default " + default_plant_id() + ")");
}

// The plant a command runs: `name` (from --plant) or the default plant.
inline std::string plant_or_default(const std::string& name) {
  if (name.empty()) return default_plant_id();
  if (!is_plant(name)) {
    try {
      unknown_plant(name);
    } catch (const UnknownPlant& e) {
      throw cli::UsageError(std::string("--plant: ") + e.what());
    }
  }
  return name;
}

}  // namespace imb::plants
