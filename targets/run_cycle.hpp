#pragma once
// One period of a target's main loop, generic over the HAL ports: read the
// clock and the sensor, run the control step, write the actuator, report the
// acknowledgement back, publish telemetry. Static polymorphism only: every
// call resolves at compile time on the hot path. A driver, not an interface:
// it lives with the targets, over the concepts of hal/.
#include "core/control/control_step.hpp"
#include "hal/actuator_port.hpp"
#include "hal/clock.hpp"
#include "hal/sensor_port.hpp"
#include "hal/telemetry.hpp"

namespace imbrt::hal {

// Step is a ControlStepT<Plant, ...>; the sample and output types are its plant's.
template <class Plant, MonotonicClock Clock, SensorPort<SensorSampleT<Plant>> Sensor, ActuatorPort Actuator,
          Telemetry<StepOutputT<Plant>> Telem, class Step>
StepOutputT<Plant> run_cycle(Clock& clock, Sensor& sensor, Step& step, Actuator& actuator, Telem& telemetry) {
  const Tick now = clock.now();
  SensorSampleT<Plant> sample;
  sensor.read(sample);
  const StepOutputT<Plant> out = step.step(sample, now);
  step.acknowledge(actuator.write(out.command));
  telemetry.publish(step.health(), out);
  return out;
}

}  // namespace imbrt::hal
