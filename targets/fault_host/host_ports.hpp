#pragma once
// Host implementations of the HAL ports for the fault-injection target: a
// simulated clock, a sensor port fed by the faulty link, an actuator port
// that may lose commands, and telemetry that keeps the last record.
#include <cstdint>
#include <random>
#include <vector>

#include "core/plants/cartpole/runtime.hpp"
#include "core/control/health.hpp"
#include "core/base/tick.hpp"
#include "hal/actuator_port.hpp"
#include "hal/clock.hpp"
#include "hal/sensor_port.hpp"
#include "hal/telemetry.hpp"

namespace imb::fault {

class SimClock {
 public:
  explicit SimClock(imbrt::Tick start) : now_(start) {}
  imbrt::Tick now() const { return now_; }
  void advance(std::uint32_t ticks) { now_ += ticks; }  // wraps like the hardware counter

 private:
  imbrt::Tick now_;
};

// Frames that arrived this period go through the runtime's frame receiver;
// the newest accepted one is the period's sample.
class LinkSensorPort {
 public:
  void deliver(std::vector<imbrt::cartpole::SensorFrameBytes> frames) { pending_ = std::move(frames); }
  void read(imbrt::cartpole::SensorSample& out) {
    bad_ = 0;
    out_of_order_ = 0;
    out = imbrt::cartpole::SensorSample{};
    for (const auto& f : pending_) {
      const imbrt::FrameVerdict v = receiver_.receive(f, out);
      if (v == imbrt::FrameVerdict::bad_crc || v == imbrt::FrameVerdict::wrong_size) ++bad_;
      if (v == imbrt::FrameVerdict::duplicate || v == imbrt::FrameVerdict::out_of_order) ++out_of_order_;
    }
    pending_.clear();
  }
  int frames_bad() const { return bad_; }            // this period
  int frames_out_of_order() const { return out_of_order_; }

 private:
  imbrt::cartpole::FrameReceiver receiver_;
  std::vector<imbrt::cartpole::SensorFrameBytes> pending_;
  int bad_ = 0;
  int out_of_order_ = 0;
};

// A lost command is never acknowledged and the actuator keeps applying the
// previous one (zero-order hold), like a motor driver on a bus.
class LossyActuatorPort {
 public:
  LossyActuatorPort(double loss_probability, std::uint64_t seed) : p_(loss_probability), rng_(seed) {}
  bool write(float command) {
    const bool lost = uniform_(rng_) < p_;
    last_lost_ = lost;
    if (!lost) applied_ = command;
    return !lost;
  }
  float applied() const { return applied_; }
  bool last_lost() const { return last_lost_; }

 private:
  double p_;
  std::mt19937_64 rng_;
  std::uniform_real_distribution<double> uniform_{0.0, 1.0};
  float applied_ = 0;
  bool last_lost_ = false;
};

struct LastRecordTelemetry {
  imbrt::HealthRecord health{};
  imbrt::cartpole::StepOutput output{};
  void publish(const imbrt::HealthRecord& h, const imbrt::cartpole::StepOutput& o) {
    health = h;
    output = o;
  }
};

static_assert(imbrt::hal::MonotonicClock<SimClock>);
static_assert(imbrt::hal::SensorPort<LinkSensorPort, imbrt::cartpole::SensorSample>);
static_assert(imbrt::hal::ActuatorPort<LossyActuatorPort>);
static_assert(imbrt::hal::Telemetry<LastRecordTelemetry, imbrt::cartpole::StepOutput>);

}  // namespace imb::fault
