#pragma once
// One period of a target's main loop, generic over the HAL ports: read the
// clock and the sensor, run the control step, write the actuator, report the
// acknowledgement back, publish telemetry. Static polymorphism only: every
// call resolves at compile time on the hot path.
#include "core/control/control_step.hpp"
#include "hal/actuator_port.hpp"
#include "hal/clock.hpp"
#include "hal/sensor_port.hpp"
#include "hal/telemetry.hpp"

namespace imbrt::hal {

template <MonotonicClock Clock, SensorPort Sensor, ActuatorPort Actuator, Telemetry Telem,
          class Step>
StepOutput run_cycle(Clock& clock, Sensor& sensor, Step& step, Actuator& actuator, Telem& telemetry) {
  const Tick now = clock.now();
  SensorSample sample;
  sensor.read(sample);
  const StepOutput out = step.step(sample, now);
  step.acknowledge(actuator.write(out.command));
  telemetry.publish(step.health(), out);
  return out;
}

}  // namespace imbrt::hal
