#pragma once
// A deterministic example blob in a registered plant's shapes (its profile's
// compiled networks), for demos and tests before (or without) a trained
// controller. Weights are seeded random numbers, NOT a trained policy.
// Normalisation: the plant task's example ranges when it has them
// (kExampleStateRange, kExampleFallbackGains, kExampleVeOutputScale in
// sim/<plant>.hpp), else its trainer defaults (obs.scale, the default LQR
// fallback, 1 / ve.delta_scale).
#include <cstdint>
#include <string_view>

#include "tools/blob/host_blob.hpp"

namespace imb {

// actor and VE: the profile's layers, Glorot-uniform weights (the VE
// residual, its last layer at gain 0.5); fallback: linear gains. float32;
// bridge horizon 10. Same plant and seed ⇒ bit-identical blob. Throws
// plants::UnknownPlant for an unregistered plant.
HostBlob make_example_blob(std::uint64_t seed, std::string_view plant_id);
HostBlob make_example_blob(std::uint64_t seed);  // the default plant's

}  // namespace imb
