#pragma once
// Runs a blob's network through core's compiled models of the blob's plant
// (its profile, core/plants/<plant>/profile.hpp, selected by the blob's
// plant_id through the registry, tools/plants/) — the very code the firmware
// runs — choosing float or Fixed16 from the blob's number type.
#include <cstdint>
#include <span>
#include <vector>

#include "tools/blob/host_blob.hpp"

namespace imb {

using InputRows = std::vector<std::vector<float>>;

// Parses `bytes`, loads the network of `role` into the plant's Actor / Ve /
// Fallback<float or Fixed16> and returns one output row per input row.
// Throws std::runtime_error naming the core Status when parsing or loading
// fails (e.g. shape_mismatch for a blob that is not in its plant's shapes)
// or the blob's plant is not registered, and std::invalid_argument for a
// row of the wrong width or the critic role.
InputRows run_core_network(std::span<const std::uint8_t> bytes, Role role, const InputRows& rows);

}  // namespace imb
