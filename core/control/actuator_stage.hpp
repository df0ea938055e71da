#pragma once
// The last stage before the actuator: whatever the controller produced, what
// leaves here is finite, within the actuator range and rate-limited. A
// non-finite request is replaced by the previous command (held, not jumped
// to zero) and counted, so no NaN or Inf ever reaches the actuator.
#include <cmath>
#include <cstdint>

#include "core/base/choose.hpp"
#include "core/base/finite.hpp"

namespace imbrt {

struct ActuatorConfig {
  float limit = 1.0f;       // |command| ≤ limit (actor units; force = action_scale · command)
  // |command_k − command_{k−1}| ≤ max_delta per period. A property of the
  // actuator: the cart-pole's (Gym's) force has no slew limit and its actor
  // was trained without one — a 0.5 limit measurably hurt it (worst |θ| in
  // nominal episodes 0.162 vs 0.147 rad), so the default allows a full swing.
  float max_delta = 2.0f;
};

struct ActuatorOutput {
  float command = 0;
  bool sanitised = false;   // the request was NaN/Inf
  bool clamped = false;     // the request was beyond the range
  bool rate_limited = false;
};

// Without a branch on the data (the control step's constant time).
inline float clamp_to(float v, float lo, float hi) { return choose(v < lo, lo, choose(v > hi, hi, v)); }

inline ActuatorOutput shape_command(const ActuatorConfig& cfg, float request, float previous) {
  // Selects, not branches: the same work for a finite request and a NaN.
  ActuatorOutput out;
  const float prev = choose(is_finite(previous), previous, 0.0f);
  out.sanitised = !is_finite(request);
  const float v = choose(out.sanitised, prev, request);
  const float ranged = clamp_to(v, -cfg.limit, cfg.limit);
  out.clamped = ranged != v;
  const float limited = clamp_to(ranged, prev - cfg.max_delta, prev + cfg.max_delta);
  out.rate_limited = limited != ranged;
  out.command = clamp_to(limited, -cfg.limit, cfg.limit);
  return out;
}

}  // namespace imbrt
