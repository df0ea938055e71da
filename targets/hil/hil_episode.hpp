#pragma once
// A host-in-the-loop episode in lockstep (docs/link-protocol.md, HEARTBEAT):
// the plant runs here, the control step on the device at the far end of a
// byte link; the loop is the in-process target's (targets/fault_host/
// lockstep.hpp), generic over the plant (a profile and its simulation), with
// the device as its controller. Per period: the plant's state through the scenario's
// sensor injectors, as SENSOR_SAMPLE through the downlink injector, then the
// period's HEARTBEAT; the device's frames until its HEARTBEAT echo, its
// ACTUATOR_COMMAND through the uplink injector; apply the command of this
// period to the actuator (none: it holds the last), step the plant, and tell
// the device in the next period which command the actuator took (ACK), so its
// VE predicts with what was really applied. Heartbeats, ACKs and telemetry
// are never faulted: they are the simulation's clock, the actuator's
// feedback and the probe.
// Deterministic: the device's only clock is the heartbeat, and the injectors
// draw a fixed number of times per period. The seeds are the in-process
// campaign's (sensor stream 1, link stream 2, actuator stream 3), so a
// scenario's sensor, downlink and actuator faults are the same faults there
// and here.
// Generic over the link: QemuLink, or a test's in-process device. The control
// period is the device's (its HELLO), else the profile's.
#include <cmath>
#include <cstdint>
#include <functional>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include "core/link/frame_decoder.hpp"
#include "core/link/link_receiver.hpp"
#include "core/link/link_sender.hpp"
#include "core/link/messages.hpp"
#include "targets/fault_host/episode.hpp"
#include "targets/fault_host/host_ports.hpp"
#include "targets/fault_host/link_injector.hpp"
#include "targets/fault_host/lockstep.hpp"
#include "targets/fault_host/sensor_injector.hpp"
#include "targets/fault_host/wire_frame.hpp"

namespace imb::hil {

struct HilOptions {
  int steps = 300;
  std::uint64_t seed = 1;                // plant reset (the in-process campaign's stream 0)
  std::uint32_t session_nonce = 0x1D5EEDu;  // non-zero
  imbrt::Tick start_tick = 0xFFF00000u;  // wraps early on purpose, like the campaign
  int reply_timeout_ms = 10000;          // real time: a device that hangs fails the episode
  int hello_attempts = 3;
  int announce_timeout_ms = -1;  // wait for the boot announcement; < 0: reply_timeout_ms (0: the device already runs)
  std::vector<fault::TracePoint>* trace = nullptr;  // if set: the true state per step (the estimate stays on the device: NaN)
  fault::Scenario scenario{};  // its sensor and actuator faults, and its link faults on the downlink (samples)
  fault::LinkFaults uplink{};  // faults on the device's commands
  // Runs before period k's frames (the plant stands still): e.g. a deploy on
  // the session's sender and receiver (targets/hil/deploy_host.hpp). A
  // non-empty return ends the episode with that error.
  std::function<std::string(int k, imbrt::link::LinkSender&, imbrt::link::LinkReceiver&)> between_periods{};
  // Called with the device's HELLO once the session is open (e.g. to say
  // whether it is a development firmware), before period 0.
  std::function<void(const imbrt::link::HelloMsg&)> on_device_hello{};
};

using fault::WireFrame;  // one encoded frame, both delimiters included

// The plant a HELLO names (its NUL-padded plant_id field).
inline std::string hello_plant_id(const imbrt::link::HelloMsg& h) {
  std::size_t n = 0;
  while (n < h.plant_id.size() && h.plant_id[n] != '\0') ++n;
  return std::string(h.plant_id.data(), n);
}

struct HilResult {
  std::string error;  // empty: the episode ran to its end (or the pole fell)
  int steps = 0;
  bool survived = false;
  std::vector<double> worst;  // the plant's worst-case values (its monitor's kReported)
  int commands_applied = 0;
  int commands_missing = 0;  // periods without an ACTUATOR_COMMAND of that tick
  int commands_lost_at_actuator = 0;  // arrived, but the scenario's actuator lost them
  int nonfinite_commands = 0;
  imbrt::link::HelloMsg device_hello{};
  bool other_plant = false;  // the device's HELLO names another plant than P: no period ran (error says which)
  bool announced = false;  // the device's boot announcement was seen
  imbrt::link::TelemetryMsg device{};  // the last telemetry
  imbrt::link::LinkCounters host{};    // the host receiver's counters
  int samples_sent = 0;                // sensor frames the host sent (before the downlink's faults)
  int downlink_faulted = 0;            // periods whose sample the downlink injector lost, corrupted, duplicated or held
  int uplink_faulted = 0;              // the same for the device's commands
  std::vector<float> commands;         // per period, the device's command as received (NaN: none arrived)
};

template <class Link, imbrt::PlantProfile P, class Sim>
  requires fault::LockstepPlant<Sim, P>
class HilHost {
 public:
  HilHost(Link& link, const HilOptions& o) : link_(link), o_(o) {}

  HilResult run() {
    HilResult r;
    r_ = &r;
    if (!handshake(r)) return r;
    if (const std::string theirs = hello_plant_id(r.device_hello); theirs != P::kPlantId) {
      r.other_plant = true;
      r.error = "the firmware runs plant '" + theirs + "', not '" + P::kPlantId + "'";
      return r;
    }
    const std::uint32_t period =
        r.device_hello.control_period_us != 0 ? r.device_hello.control_period_us : P::kControlPeriodUs;
    uplink_.emplace(o_.uplink, fault::derive_seed(o_.seed, 4));
    const fault::LockstepOptions lo{o_.seed, o_.steps, o_.start_tick, period};
    const fault::LockstepOutcome out = fault::run_lockstep<P, Sim>(o_.scenario, lo, *this, o_.trace);
    r.steps = out.steps;
    r.worst = out.worst;
    r.survived = r.error.empty() && out.survived;
    r.host = rx_.counters();
    return r;
  }

  // The lockstep loop's controller (targets/fault_host/lockstep.hpp): the device.
  void start(imbrt::Tick) {}
  bool before_period(int k, imbrt::Tick) {
    if (o_.between_periods) {
      r_->error = o_.between_periods(k, tx_, rx_);
      if (!r_->error.empty()) return false;
    }
    if (acked_) {
      link_.write(wire_frame(imbrt::link::AckMsg{static_cast<std::uint8_t>(imbrt::link::MsgType::actuator_command),
                                                 imbrt::link::NackReason::none, 0, *acked_}));
      acked_.reset();
    }
    return true;
  }
  WireFrame encode(const imbrt::link::SensorSampleMsg& m) {
    ++r_->samples_sent;
    return wire_frame(m);
  }
  std::optional<fault::PeriodOutcome<P>> period(int k, fault::SimClock& clock, const fault::SensorEmission<P>&,
                                                fault::LinkDelivery&& down, fault::LossyActuatorPort& actuator) {
    HilResult& r = *r_;
    const imbrt::Tick tick = clock.now();
    if (down.faults != 0) ++r.downlink_faulted;
    for (const WireFrame& f : down.frames) link_.write(f);
    link_.write(wire_frame(imbrt::link::HeartbeatMsg{tick, static_cast<std::uint32_t>(k)}));
    uplink_used_ = false;
    bool commanded = false;
    float command = 0;
    if (!await_period(tick, commanded, command, r)) return std::nullopt;
    r.commands.push_back(commanded ? command : std::nanf(""));
    if (!uplink_used_ && uplink_->transmit(std::nullopt).faults != 0) ++r.uplink_faulted;  // one draw set a period
    fault::PeriodOutcome<P> p;
    p.command = command;
    p.estimate.fill(std::nanf(""));  // the estimate stays on the device
    if (commanded) {
      ++r.commands_applied;
      if (!std::isfinite(command)) ++r.nonfinite_commands;
      if (actuator.write(command)) {
        acked_ = tick;
      } else {
        ++r.commands_lost_at_actuator;
        p.actuator_lost = true;
      }
    } else {
      ++r.commands_missing;
    }
    return p;
  }

 private:
  // Waits for the device's announcement (it may already be past), opens the
  // session and waits for the device's HELLO in it.
  bool handshake(HilResult& r) {
    next_event(o_.announce_timeout_ms < 0 ? o_.reply_timeout_ms : o_.announce_timeout_ms, r,
               [&](imbrt::link::LinkEvent e) { return e == imbrt::link::LinkEvent::announced; });
    r.error.clear();
    tx_.start(o_.session_nonce);
    rx_.open_session(o_.session_nonce);
    for (int attempt = 0; attempt < o_.hello_attempts; ++attempt) {
      imbrt::link::HelloMsg hello;
      hello.role = imbrt::link::Role::host;
      link_.write(wire_frame(hello));
      if (next_event(o_.reply_timeout_ms, r, [&](imbrt::link::LinkEvent e) {
            return e == imbrt::link::LinkEvent::frame && rx_.frame().header.type == imbrt::link::MsgType::hello;
          })) {
        imbrt::link::decode_message(rx_.frame(), r.device_hello);
        if (o_.on_device_hello) o_.on_device_hello(r.device_hello);
        r.error.clear();
        return true;
      }
    }
    r.error = "the device did not answer HELLO";
    r.host = rx_.counters();
    return false;
  }

  // Reads until the device's HEARTBEAT echo of `tick`; the device's command
  // passes the uplink injector on its way.
  bool await_period(imbrt::Tick tick, bool& commanded, float& command, HilResult& r) {
    using imbrt::link::LinkEvent;
    using imbrt::link::MsgType;
    return next_frame_event(o_.reply_timeout_ms, r, [&](LinkEvent e) {
      if (e == LinkEvent::announced) {
        r.announced = true;
        r.error = "the device restarted mid-episode";
        return true;
      }
      if (e != LinkEvent::frame) return false;
      const imbrt::link::RawFrame& f = rx_.frame();
      if (f.header.type == MsgType::actuator_command) {
        imbrt::link::ActuatorCommandMsg m;
        if (imbrt::link::decode_message(f, m) == imbrt::link::DecodeStatus::ok && m.tick == tick) {
          commanded = true;
          command = m.command;
        }
      } else if (f.header.type == MsgType::telemetry) {
        imbrt::link::decode_message(f, r.device);
      } else if (f.header.type == MsgType::heartbeat) {
        imbrt::link::HeartbeatMsg hb;
        return imbrt::link::decode_message(f, hb) == imbrt::link::DecodeStatus::ok && hb.tick == tick;
      }
      return false;
    }) && r.error.empty();
  }

  // Like next_event, but cuts the byte stream into frames first, so that an
  // ACTUATOR_COMMAND (recognised by a probe decoder) goes through the uplink
  // injector before the receiver sees it, in its place in the stream.
  template <class Done>
  bool next_frame_event(int timeout_ms, HilResult& r, Done done) {
    for (;;) {
      std::byte b;
      while (link_.read(b)) {
        cut_.push_back(b);
        if (b != std::byte{0}) continue;
        WireFrame f = std::move(cut_);
        cut_ = {std::byte{0}};
        if (f.size() <= 2) continue;  // idle fill
        for (const WireFrame& g : through_uplink(f, r))
          for (std::byte x : g) {
            const imbrt::link::LinkEvent e = rx_.push(x);
            if (e == imbrt::link::LinkEvent::announced) r.announced = true;
            if (e != imbrt::link::LinkEvent::none && done(e)) return true;
          }
      }
      if (!link_.wait_readable(timeout_ms)) {
        r.error = "no answer from the device within " + std::to_string(timeout_ms) + " ms";
        return false;
      }
    }
  }

  std::vector<WireFrame> through_uplink(const WireFrame& f, HilResult& r) {
    bool is_command = false;
    for (std::byte x : f)
      if (probe_.push(x).step == imbrt::link::FrameStep::frame)
        is_command = probe_.frame().header.type == imbrt::link::MsgType::actuator_command;
    if (!is_command || uplink_used_) return {f};
    uplink_used_ = true;
    fault::BasicLinkDelivery<WireFrame> d = uplink_->transmit(f);
    if (d.faults != 0) ++r.uplink_faulted;
    return std::move(d.frames);
  }

  // Feeds received bytes to the receiver until `done(event)` or the timeout.
  template <class Done>
  bool next_event(int timeout_ms, HilResult& r, Done done) {
    for (;;) {
      std::byte b;
      while (link_.read(b)) {
        const imbrt::link::LinkEvent e = rx_.push(b);
        if (e == imbrt::link::LinkEvent::announced) r.announced = true;
        if (e != imbrt::link::LinkEvent::none && done(e)) return true;
      }
      if (!link_.wait_readable(timeout_ms)) {
        r.error = "no answer from the device within " + std::to_string(timeout_ms) + " ms";
        return false;
      }
    }
  }

  template <class M>
  WireFrame wire_frame(const M& m) {
    return fault::encode_wire_frame(tx_, m);
  }

  Link& link_;
  HilOptions o_;
  imbrt::link::LinkReceiver rx_{imbrt::link::Role::host};
  imbrt::link::LinkSender tx_{};
  imbrt::link::FrameDecoder probe_{imbrt::link::Role::host};  // classifies frames for the uplink injector
  WireFrame cut_{std::byte{0}};  // the frame being cut from the stream (with a leading delimiter)
  std::optional<fault::BasicLinkInjector<WireFrame>> uplink_;
  bool uplink_used_ = false;  // this period's command went through the uplink injector
  std::optional<imbrt::Tick> acked_;  // the command the actuator took last period
  HilResult* r_ = nullptr;            // the episode's result, while run() runs
};

// One HIL episode of plant P simulated by Sim: run_hil_episode<P, Sim>(link, o).
template <imbrt::PlantProfile P, class Sim, class Link>
  requires fault::LockstepPlant<Sim, P>
HilResult run_hil_episode(Link& link, const HilOptions& o) {
  return HilHost<Link, P, Sim>(link, o).run();
}

}  // namespace imb::hil
