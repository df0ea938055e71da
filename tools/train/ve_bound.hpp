#pragma once
// The calibrated one-step error bound an exported blob carries for its VE
// (docs/blob-format.md, "VE error bound"): on held-out real transitions, the
// blob's own VE run through core's compiled model (what the runtime runs),
// |prediction − s′| per state dimension, physical units, at a quantile.
#include <cstdint>
#include <vector>

#include "tools/train/replay_buffer.hpp"

namespace imb::train {

inline constexpr double kVeBoundQuantile = 0.999;

// Per dimension, the smallest e with at least `quantile` of the transitions of
// `heldout` within e; empty when `heldout` is empty or the blob has no VE.
// Throws std::runtime_error when a prediction is not finite (no bound is
// better than a NaN one) or the blob does not load.
std::vector<float> measure_ve_bound(const std::vector<std::uint8_t>& blob, const ReplayBuffer& heldout,
                                    double quantile = kVeBoundQuantile);

}  // namespace imb::train
