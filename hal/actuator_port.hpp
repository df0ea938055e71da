#pragma once
// An actuator port takes one command per period (actor units, already shaped
// by the runtime) and answers whether the actuator acknowledged it. An
// unacknowledged command means the actuator keeps applying the previous one.
#include <concepts>

namespace imbrt::hal {

template <class P>
concept ActuatorPort = requires(P& p, float command) {
  { p.write(command) } -> std::same_as<bool>;
};

}  // namespace imbrt::hal
