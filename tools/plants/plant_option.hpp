#pragma once
// `--plant NAME` for every command that runs a plant: one option text, one
// check (an unknown name is a usage error, exit 2, naming the known plants).
#include <string>

#include <CLI/CLI.hpp>

#include "tools/plants/plant_dispatch.hpp"

namespace imb::plants {

inline CLI::Option* add_plant_option(CLI::App& cmd, std::string& plant) {
  return cmd.add_option("--plant", plant,
                        "Plant: " + plant_id_list() + " (default " + default_plant_id() + ")");
}

// The plant a command runs: `name` (from --plant) or the default plant.
inline std::string plant_or_default(const std::string& name) {
  if (name.empty()) return default_plant_id();
  return known_plant(name, "--plant");
}

// `--plant NAME` of a command that reads a blob: the plant the blob must be
// for; not given, the blob's own plant_id selects it (tools/blob/plant_check.hpp).
inline CLI::Option* add_blob_plant_option(CLI::App& cmd, std::string& plant) {
  return cmd.add_option("--plant", plant,
                        "Plant the blob must be for: " + plant_id_list() + " (default: the blob's plant_id)");
}

}  // namespace imb::plants
