#pragma once
// The device end of the link protocol in lockstep mode (docs/link-protocol.md,
// HEARTBEAT): samples arrive as SENSOR_SAMPLE frames, each host HEARTBEAT is
// one control period at its tick — run_cycle over the HAL ports below — and
// is answered with ACTUATOR_COMMAND, TELEMETRY and the HEARTBEAT echo. The
// host ACKs (detail = its tick) each command the actuator took; a command
// not acked by the next period was not applied, and the step is told so
// before it runs again (acknowledge(false): its VE predicts with the action
// the actuator really holds).
// Generic over the byte link and the control step, header-only and heap-free,
// so the firmware runs it on the UART and host tests on a byte queue.
#include <array>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <type_traits>

#include "core/blob/blob_view.hpp"
#include "core/control/control_step.hpp"
#include "core/control/sample.hpp"
#include "core/link/link_receiver.hpp"
#include "core/link/link_sender.hpp"
#include "core/link/messages.hpp"
#include "core/plants/plant_profile.hpp"
#include "hal/byte_link.hpp"
#include "targets/run_cycle.hpp"

namespace imbrt::link {

// The period's clock: the tick of the heartbeat being served.
struct HeartbeatClock {
  Tick tick = 0;
  Tick now() const { return tick; }
};

// The newest sample accepted since the last period; consumed by read().
template <class Plant>
struct StagedSensorPort {
  SensorSampleT<Plant> staged{};
  void read(SensorSampleT<Plant>& out) {
    out = staged;
    staged = SensorSampleT<Plant>{};
  }
};

// The actuator is on the far side of the link: whether it took the command
// is known only from the host's ACK in the next period (LinkDevice).
struct LinkActuatorPort {
  float last = 0;
  bool write(float command) {
    last = command;
    return true;
  }
};

template <class Plant>
struct LastHealthTelemetry {
  HealthRecord health{};
  void publish(const HealthRecord& h, const StepOutputT<Plant>&) { health = h; }
};

// A device that takes no deploys: BLOB_* frames are NACKed `unsupported`.
struct NoDeploy {};

// Plant is the step's plant profile: a SENSOR_SAMPLE carries kWireStateDim
// floats, the plant's channels the first kStateDim of them (the rest 0, as
// the host sends them: targets/fault_host/host_ports.hpp).
// Deploy (targets/mps2/deploy_receiver.hpp) answers the BLOB_* frames.
template <PlantProfile Plant, hal::ByteLink Link, class Step, class Deploy = NoDeploy>
class LinkDevice {
  static_assert(Plant::kStateDim <= kWireStateDim, "a plant with more channels than a SENSOR_SAMPLE carries");
  static_assert(hal::SensorPort<StagedSensorPort<Plant>, SensorSampleT<Plant>>);
  static_assert(hal::Telemetry<LastHealthTelemetry<Plant>, StepOutputT<Plant>>);

 public:
  LinkDevice(Link& link, Step& step, const HelloMsg& hello) : link_(link), step_(step), hello_(hello) {
    hello_.role = Role::device;
  }
  LinkDevice(Link& link, Step& step, const HelloMsg& hello, Deploy& deploy) : LinkDevice(link, step, hello) {
    deploy_ = &deploy;
  }

  // The boot announcement (session 0): tells the host to open a session.
  void announce() {
    tx_.start(0);
    send(hello_);
  }

  // Serves whatever bytes have arrived; returns after each one.
  void poll() {
    std::byte b;
    if (link_.read(b)) on_byte(b);
  }

  void on_byte(std::byte b) {
    const LinkEvent e = rx_.push(b);
    if (e == LinkEvent::session_opened) {
      tx_.start(rx_.session());
      sensor_ = StagedSensorPort<Plant>{};
      step_started_ = false;
      if constexpr (!std::is_same_v<Deploy, NoDeploy>) deploy_->abandon();  // a transfer does not outlive its session
      send(hello_);
      return;
    }
    if (e != LinkEvent::frame) return;
    const RawFrame& f = rx_.frame();
    switch (f.header.type) {
      case MsgType::hello: send(hello_); break;  // a retransmission: our answer was lost
      case MsgType::sensor_sample: stage(f); break;
      case MsgType::heartbeat: serve_period(f); break;
      case MsgType::ack: take_ack(f); break;
      case MsgType::blob_begin:
      case MsgType::blob_chunk:
      case MsgType::blob_commit:
        if constexpr (!std::is_same_v<Deploy, NoDeploy>) {
          answer(deploy_->on_frame(f));
          break;
        }
        [[fallthrough]];
      default: send(NackMsg{static_cast<std::uint8_t>(f.header.type), NackReason::unsupported, f.header.sequence, 0});
    }
  }

  const LinkCounters& counters() const { return rx_.counters(); }
  std::uint32_t periods() const { return periods_; }

 private:
  void stage(const RawFrame& f) {
    SensorSampleMsg m;
    if (decode_message(f, m) != DecodeStatus::ok) return;
    sensor_.staged.present = true;
    sensor_.staged.sequence = f.header.sequence;
    sensor_.staged.stamp = m.stamp;
    if constexpr (Plant::kStateDim == kWireStateDim) {
      sensor_.staged.value = m.value;
    } else {
      for (int i = 0; i < Plant::kStateDim; ++i) sensor_.staged.value[i] = m.value[i];
    }
  }

  void take_ack(const RawFrame& f) {
    AckMsg a;
    if (decode_message(f, a) != DecodeStatus::ok) return;
    if (a.acked_type == static_cast<std::uint8_t>(MsgType::actuator_command) && commanded_ && a.detail == command_tick_)
      command_acked_ = true;
  }

  void serve_period(const RawFrame& f) {
    HeartbeatMsg hb;
    if (decode_message(f, hb) != DecodeStatus::ok) return;
    clock_.tick = hb.tick;
    if (!step_started_) {
      step_.reset(hb.tick);  // each session is a run of its own
      commanded_ = false;
    }
    step_started_ = true;
    if (commanded_ && !command_acked_) step_.acknowledge(false);  // the actuator still holds the one before
    const bool used = sensor_.staged.present;
    const std::uint16_t used_sequence = static_cast<std::uint16_t>(sensor_.staged.sequence);
    const StepOutputT<Plant> out = hal::run_cycle<Plant>(clock_, sensor_, step_, actuator_, telemetry_);
    ++periods_;

    ActuatorCommandMsg cmd;
    cmd.tick = hb.tick;
    cmd.sample_used = used;
    cmd.sample_sequence = used_sequence;
    cmd.mode = static_cast<std::uint8_t>(out.mode);
    cmd.command = actuator_.last;
    send(cmd);
    commanded_ = true;
    command_acked_ = false;
    command_tick_ = hb.tick;
    send(telemetry());
    send(HeartbeatMsg{hb.tick, periods_});
  }

  TelemetryMsg telemetry() const {
    const HealthRecord& h = telemetry_.health;
    TelemetryMsg t;
    t.mode = static_cast<std::uint8_t>(h.mode);
    t.last_verdict = static_cast<std::uint8_t>(h.last_verdict);
    t.steps = h.steps;
    t.fallback_activations = h.fallback_activations;
    t.safe_stop_activations = h.safe_stop_activations;
    t.commands_sanitised = h.commands_sanitised;
    t.frames_accepted = rx_.counters().frames_accepted;
    t.idle_delimiters = rx_.counters().idle_delimiters;
    t.frames_dropped = rx_.counters().dropped;
    return t;
  }

  template <class Reply>
  void answer(const Reply& r) {
    const auto type = static_cast<std::uint8_t>(r.acked_type);
    if (r.reason == NackReason::none) {
      send(AckMsg{type, NackReason::none, r.acked_sequence, r.detail});
    } else {
      send(NackMsg{type, r.reason, r.acked_sequence, r.detail});
    }
  }

  template <class M>
  void send(const M& m) {
    EncodedFrame out;
    const std::size_t n = encode_message(tx_, m, out);
    if (n != 0) link_.write(std::span<const std::byte>(out.data(), n));
  }

  Link& link_;
  Step& step_;
  HelloMsg hello_;
  LinkReceiver rx_{Role::device};
  LinkSender tx_{};
  HeartbeatClock clock_{};
  StagedSensorPort<Plant> sensor_{};
  LinkActuatorPort actuator_{};
  LastHealthTelemetry<Plant> telemetry_{};
  bool step_started_ = false;
  bool commanded_ = false;      // a command was sent in this session
  bool command_acked_ = false;  // … and the host acked it
  Tick command_tick_ = 0;
  std::uint32_t periods_ = 0;
  Deploy* deploy_ = nullptr;
};

// HELLO for a firmware running these networks, loaded from a blob (its plant id and period).
template <class Actor, class Ve, class Fallback>
HelloMsg device_hello(std::uint8_t number_type, const BlobMetadata& meta, std::uint32_t firmware_version,
                      std::uint32_t deploy_flags = HelloMsg::kDevelopmentFirmware) {
  HelloMsg h;
  h.role = Role::device;
  h.number_type = number_type;
  h.control_period_us = meta.control_period_us;
  h.networks = {shape_of<Actor>(static_cast<std::uint8_t>(imbrt::Role::actor)),
                shape_of<Ve>(static_cast<std::uint8_t>(imbrt::Role::ve)),
                shape_of<Fallback>(static_cast<std::uint8_t>(imbrt::Role::fallback))};
  std::memcpy(h.plant_id.data(), meta.plant_id.data(), h.plant_id.size());
  h.firmware_version = firmware_version;
  h.deploy_flags = deploy_flags;
  return h;
}

static_assert(hal::MonotonicClock<HeartbeatClock>);
static_assert(hal::ActuatorPort<LinkActuatorPort>);

}  // namespace imbrt::link
