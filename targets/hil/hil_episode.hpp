#pragma once
// A host-in-the-loop episode in lockstep (docs/link-protocol.md, HEARTBEAT):
// the cart-pole plant runs here, the control step on the device at the far
// end of a byte link. Per period: send the plant's state as SENSOR_SAMPLE and
// the period's HEARTBEAT, wait for the device's HEARTBEAT echo, apply the
// ACTUATOR_COMMAND that came with it (none: the actuator holds the last),
// step the plant. Deterministic: the device's only clock is the heartbeat.
// Generic over the link: QemuLink, or a test's in-process device.
#include <cmath>
#include <cstdint>
#include <random>
#include <string>

#include "core/link/link_receiver.hpp"
#include "core/link/link_sender.hpp"
#include "core/link/messages.hpp"
#include "targets/fault_host/episode.hpp"
#include "tools/plant/cartpole.hpp"

namespace imb::hil {

struct HilOptions {
  int steps = 300;
  std::uint64_t seed = 1;                // plant reset (the in-process campaign's stream 0)
  std::uint32_t session_nonce = 0x1D5EEDu;  // non-zero
  imbrt::Tick start_tick = 0xFFF00000u;  // wraps early on purpose, like the campaign
  int reply_timeout_ms = 10000;          // real time: a device that hangs fails the episode
  int hello_attempts = 3;
};

struct HilResult {
  std::string error;  // empty: the episode ran to its end (or the pole fell)
  int steps = 0;
  bool survived = false;
  double worst_theta = 0, worst_x = 0;
  int commands_applied = 0;
  int commands_missing = 0;  // periods without an ACTUATOR_COMMAND of that tick
  int nonfinite_commands = 0;
  imbrt::link::HelloMsg device_hello{};
  bool announced = false;  // the device's boot announcement was seen
  imbrt::link::TelemetryMsg device{};  // the last telemetry
  imbrt::link::LinkCounters host{};    // the host receiver's counters
};

template <class Link>
class HilHost {
 public:
  HilHost(Link& link, const HilOptions& o) : link_(link), o_(o) {}

  HilResult run() {
    HilResult r;
    if (!handshake(r)) return r;
    const std::uint32_t period = r.device_hello.control_period_us != 0 ? r.device_hello.control_period_us : 20000u;
    plant::CartPoleParams params;
    params.max_steps = o_.steps;
    plant::CartPole cartpole(params);
    std::mt19937_64 reset_rng(fault::derive_seed(o_.seed, 0));
    cartpole.reset(reset_rng);
    double applied = 0;
    for (int k = 0; k < o_.steps; ++k) {
      const imbrt::Tick tick = o_.start_tick + static_cast<std::uint32_t>(k) * period;
      const plant::CartPoleState& s = cartpole.state();
      imbrt::link::SensorSampleMsg sample;
      sample.stamp = tick;
      sample.value = {static_cast<float>(s.x), static_cast<float>(s.x_dot), static_cast<float>(s.theta),
                      static_cast<float>(s.theta_dot)};
      send(sample);
      send(imbrt::link::HeartbeatMsg{tick, static_cast<std::uint32_t>(k)});
      bool commanded = false;
      float command = 0;
      if (!await_period(tick, commanded, command, r)) break;
      if (commanded) {
        ++r.commands_applied;
        if (!std::isfinite(command)) ++r.nonfinite_commands;
        applied = command;
      } else {
        ++r.commands_missing;
      }
      const plant::StepResult sr = cartpole.step(applied);
      r.worst_theta = std::max(r.worst_theta, std::fabs(cartpole.state().theta));
      r.worst_x = std::max(r.worst_x, std::fabs(cartpole.state().x));
      r.steps = k + 1;
      if (sr.terminated) break;
    }
    r.survived = r.error.empty() && r.steps == o_.steps && !plant::cartpole_out_of_bounds(params, cartpole.state());
    r.host = rx_.counters();
    return r;
  }

 private:
  // Waits for the device's announcement (it may already be past), opens the
  // session and waits for the device's HELLO in it.
  bool handshake(HilResult& r) {
    next_event(o_.reply_timeout_ms, r, [&](imbrt::link::LinkEvent e) { return e == imbrt::link::LinkEvent::announced; });
    r.error.clear();
    tx_.start(o_.session_nonce);
    rx_.open_session(o_.session_nonce);
    for (int attempt = 0; attempt < o_.hello_attempts; ++attempt) {
      imbrt::link::HelloMsg hello;
      hello.role = imbrt::link::Role::host;
      send(hello);
      if (next_event(o_.reply_timeout_ms, r, [&](imbrt::link::LinkEvent e) {
            return e == imbrt::link::LinkEvent::frame && rx_.frame().header.type == imbrt::link::MsgType::hello;
          })) {
        imbrt::link::decode_message(rx_.frame(), r.device_hello);
        r.error.clear();
        return true;
      }
    }
    r.error = "the device did not answer HELLO";
    r.host = rx_.counters();
    return false;
  }

  // Reads until the device's HEARTBEAT echo of `tick`.
  bool await_period(imbrt::Tick tick, bool& commanded, float& command, HilResult& r) {
    using imbrt::link::LinkEvent;
    using imbrt::link::MsgType;
    return next_event(o_.reply_timeout_ms, r, [&](LinkEvent e) {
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
  void send(const M& m) {
    imbrt::link::EncodedFrame out;
    const std::size_t n = imbrt::link::encode_message(tx_, m, out);
    link_.write(std::span<const std::byte>(out.data(), n));
  }

  Link& link_;
  HilOptions o_;
  imbrt::link::LinkReceiver rx_{imbrt::link::Role::host};
  imbrt::link::LinkSender tx_{};
};

template <class Link>
HilResult run_hil_episode(Link& link, const HilOptions& o) {
  return HilHost<Link>(link, o).run();
}

}  // namespace imb::hil
