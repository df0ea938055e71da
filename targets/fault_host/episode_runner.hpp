#pragma once
// The lockstep loop behind run_episode (episode.hpp). A template over the
// model types, so tests can run it with stand-in models as well.
#include <cmath>
#include <optional>
#include <random>

#include "core/link/link_sender.hpp"
#include "core/link/messages.hpp"
#include "core/plants/cartpole/runtime.hpp"
#include "targets/run_cycle.hpp"
#include "targets/fault_host/fault_flags.hpp"
#include "targets/fault_host/host_ports.hpp"
#include "targets/fault_host/link_injector.hpp"
#include "targets/fault_host/sensor_injector.hpp"
#include "targets/fault_host/wire_frame.hpp"
#include "sim/cartpole.hpp"

namespace imb::fault {

inline imbrt::cartpole::StateVector to_sample(const plant::CartPoleState& s) {
  return imbrt::cartpole::to_state(s);
}

template <class Actor, class Ve, class Fallback>
EpisodeResult run_episode_with(const Actor& actor, const Ve& ve, const Fallback& fallback,
                               const imbrt::cartpole::ControlConfig& cfg, const Scenario& scenario,
                               const EpisodeOptions& opt, std::vector<TracePoint>* trace = nullptr) {
  plant::CartPoleParams params;
  params.max_steps = opt.steps;
  plant::CartPole cartpole(params);
  std::mt19937_64 reset_rng(derive_seed(opt.seed, 0));
  cartpole.reset(reset_rng);

  SensorInjector sensor(scenario.sensor, derive_seed(opt.seed, 1));
  LinkInjector link(scenario.link, derive_seed(opt.seed, 2));
  LossyActuatorPort actuator(scenario.actuator.loss_probability, derive_seed(opt.seed, 3));
  LinkSensorPort port;
  imbrt::link::LinkSender sensor_link;
  sensor_link.start(kSensorSession);
  port.connect(encode_wire_frame(sensor_link, imbrt::link::HelloMsg{}));
  LastRecordTelemetry telemetry;
  SimClock clock(opt.start_tick);

  imbrt::cartpole::ControlStep<Actor, Ve, Fallback> step(actor, ve, fallback, cfg);
  step.reset(clock.now());

  EpisodeResult r;
  if (trace) trace->clear();
  for (int k = 0; k < opt.steps; ++k) {
    const plant::CartPoleState truth = cartpole.state();
    const SensorEmission e = sensor.emit(k, to_sample(truth), clock.now());
    std::optional<WireFrame> frame;
    if (e.sent) {
      imbrt::link::SensorSampleMsg sample;
      sample.stamp = e.stamp;
      sample.value = e.value;
      frame = encode_wire_frame(sensor_link, sample);
    }
    LinkDelivery d = link.transmit(frame);
    port.deliver(std::move(d.frames));

    const std::uint32_t unacked_before = step.health().commands_unacknowledged;
    const imbrt::cartpole::StepOutput out = imbrt::hal::run_cycle<imbrt::cartpole::Profile>(clock, port, step, actuator, telemetry);
    for (int i = 0; i < port.frames_bad(); ++i) step.count_frame_bad();
    for (int i = 0; i < port.frames_out_of_order(); ++i) step.count_frame_out_of_order();

    if (!std::isfinite(out.command)) ++r.nonfinite_commands;
    const std::uint32_t sample_faults = e.faults | d.faults;
    const bool flagged = out.verdict != imbrt::Verdict::good || port.frames_bad() > 0 ||
                         port.frames_out_of_order() > 0;
    if (sample_faults != 0) {
      ++r.faults_injected;
      if (flagged) ++r.faults_detected;
    } else if (flagged) {
      ++r.false_alarms;
    }
    if (actuator.last_lost()) {
      ++r.faults_injected;
      if (step.health().commands_unacknowledged != unacked_before) ++r.faults_detected;
    }
    if (trace) {
      TracePoint p;
      p.step = k;
      p.x = truth.x;
      p.theta = truth.theta;
      p.estimate_x = out.estimate[0];
      p.estimate_theta = out.estimate[2];
      p.faults = sample_faults | (actuator.last_lost() ? kActuatorLost : 0u);
      p.mode = out.mode;
      p.verdict = out.verdict;
      p.command = out.command;
      trace->push_back(p);
    }

    const plant::StepResult sr = cartpole.step(actuator.applied());
    clock.advance(cfg.period_ticks);
    r.worst_theta = std::max(r.worst_theta, std::fabs(cartpole.state().theta));
    r.worst_x = std::max(r.worst_x, std::fabs(cartpole.state().x));
    r.steps = k + 1;
    if (sr.terminated) break;
  }
  r.survived = r.steps == opt.steps && !plant::cartpole_out_of_bounds(params, cartpole.state());
  r.health = step.health();
  return r;
}

template <class S>
EpisodeResult run_episode(const imbrt::CartpoleNetworks<S>& nets, const imbrt::cartpole::ControlConfig& cfg,
                          const Scenario& scenario, const EpisodeOptions& opt,
                          std::vector<TracePoint>* trace = nullptr) {
  return run_episode_with(nets.actor, nets.ve, nets.fallback, cfg, scenario, opt, trace);
}

}  // namespace imb::fault
