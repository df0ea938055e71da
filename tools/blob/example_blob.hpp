#pragma once
// A deterministic example blob in the cart-pole shapes, for demos and tests
// before (or without) a trained controller. Weights are seeded random numbers,
// NOT a trained policy; the fallback carries plausible hand-picked LQR-like gains.
#include <cstdint>

#include "tools/blob/host_blob.hpp"

namespace imb {

// Physical ranges the example normalises by (x, x_dot, theta, theta_dot):
// the cart-pole termination box and typical velocity magnitudes.
inline constexpr float kExampleStateRange[4] = {2.4f, 3.0f, 0.2095f, 3.0f};
// Fallback: action = Σ k_i·s_i (action units per state unit; force = 10 N · action).
inline constexpr float kExampleFallbackGains[4] = {1.0f, 1.5f, 18.0f, 3.0f};

// actor 4→64 ReLU→64 ReLU→1 tanh, VE 5→64 ReLU→64 ReLU→4 identity (residual),
// fallback 4→1 identity; float32. Same seed ⇒ bit-identical blob.
HostBlob make_example_blob(std::uint64_t seed);

}  // namespace imb
