#pragma once
// Host implementations of the HAL ports for the fault-injection target: a
// simulated clock, a sensor port fed by the faulty link, an actuator port
// that may lose commands, and telemetry that keeps the last record. Generic
// over the plant profile: a SENSOR_SAMPLE carries kWireStateDim floats, a
// plant's channels the first kStateDim of them (wire_sample, the rest 0).
#include <array>
#include <cstdint>
#include <random>
#include <vector>

#include "core/link/link_receiver.hpp"
#include "core/link/messages.hpp"
#include "core/control/control_step.hpp"
#include "core/control/sample.hpp"
#include "core/link/link_format.hpp"
#include "core/plants/plant_profile.hpp"
#include "core/control/health.hpp"
#include "core/base/tick.hpp"
#include "hal/actuator_port.hpp"
#include "hal/clock.hpp"
#include "hal/sensor_port.hpp"
#include "hal/telemetry.hpp"
#include "targets/fault_host/wire_frame.hpp"

namespace imb::fault {

class SimClock {
 public:
  explicit SimClock(imbrt::Tick start) : now_(start) {}
  imbrt::Tick now() const { return now_; }
  void advance(std::uint32_t ticks) { now_ += ticks; }  // wraps like the hardware counter

 private:
  imbrt::Tick now_;
};

// A plant's state as a SENSOR_SAMPLE's value, and back.
template <imbrt::PlantProfile P>
std::array<float, imbrt::link::kWireStateDim> wire_sample(const typename P::State& s) {
  static_assert(P::kStateDim <= imbrt::link::kWireStateDim, "a plant with more channels than a SENSOR_SAMPLE carries");
  std::array<float, imbrt::link::kWireStateDim> w{};
  for (int i = 0; i < P::kStateDim; ++i) w[i] = s[i];
  return w;
}
template <imbrt::PlantProfile P>
typename P::State plant_sample(const std::array<float, imbrt::link::kWireStateDim>& w) {
  typename P::State s{};
  for (int i = 0; i < P::kStateDim; ++i) s[i] = w[i];
  return s;
}

// The in-process sensor link's session nonce (any non-zero value: one session an episode).
inline constexpr std::uint32_t kSensorSession = 0x5E550001u;

// The period's frames go through the firmware's link receiver
// (core/link/link_receiver.hpp, role device); the newest SENSOR_SAMPLE it
// accepts is the period's sample. connect() opens the session with the
// sender's HELLO, as the device adopts the host's.
template <imbrt::PlantProfile P>
class LinkSensorPort {
 public:
  bool connect(const WireFrame& hello) {
    bool opened = false;
    for (std::byte b : hello) opened = rx_.push(b) == imbrt::link::LinkEvent::session_opened || opened;
    return opened;
  }
  void deliver(std::vector<WireFrame> frames) { pending_ = std::move(frames); }
  void read(imbrt::SensorSampleT<P>& out) {
    bad_ = 0;
    out_of_order_ = 0;
    out = imbrt::SensorSampleT<P>{};
    for (const WireFrame& f : pending_)
      for (std::byte b : f) take(rx_.push(b), out);
    // The line idles until the next period: one more delimiter ends a frame
    // whose own closing delimiter was corrupted, in this period, as the next
    // frame's opening delimiter (the HEARTBEAT's under imb hil) does on a real link.
    take(rx_.push(std::byte{0}), out);
    pending_.clear();
  }
  int frames_bad() const { return bad_; }            // this period
  int frames_out_of_order() const { return out_of_order_; }
  const imbrt::link::LinkCounters& counters() const { return rx_.counters(); }

 private:
  void take(imbrt::link::LinkEvent e, imbrt::SensorSampleT<P>& out) {
    using imbrt::link::DropReason;
    if (e == imbrt::link::LinkEvent::dropped) {
      const DropReason r = rx_.last_drop();
      // Intact frames outside the session or not newer than its last: duplicates, reordering, replays.
      const bool order = r == DropReason::replayed || r == DropReason::stale_session ||
                         r == DropReason::wrong_session || r == DropReason::no_session;
      ++(order ? out_of_order_ : bad_);
      return;
    }
    if (e != imbrt::link::LinkEvent::frame || rx_.frame().header.type != imbrt::link::MsgType::sensor_sample) return;
    imbrt::link::SensorSampleMsg m;
    if (imbrt::link::decode_message(rx_.frame(), m) != imbrt::link::DecodeStatus::ok) return;
    out.present = true;
    out.sequence = rx_.frame().header.sequence;
    out.stamp = m.stamp;
    out.value = plant_sample<P>(m.value);
  }

  imbrt::link::LinkReceiver rx_{imbrt::link::Role::device};
  std::vector<WireFrame> pending_;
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

template <imbrt::PlantProfile P>
struct LastRecordTelemetry {
  imbrt::HealthRecord health{};
  imbrt::StepOutputT<P> output{};
  void publish(const imbrt::HealthRecord& h, const imbrt::StepOutputT<P>& o) {
    health = h;
    output = o;
  }
};

static_assert(imbrt::hal::MonotonicClock<SimClock>);
static_assert(imbrt::hal::ActuatorPort<LossyActuatorPort>);

}  // namespace imb::fault
