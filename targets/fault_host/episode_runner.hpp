#pragma once
// The in-process side of the lockstep loop (lockstep.hpp): the runtime's
// control step in this process, its sensor samples through the firmware's
// link receiver, its commands to the lossy actuator, and the detection
// counts. A template over the plant and the model types, so tests can run it
// with stand-in models as well.
#include <cmath>
#include <optional>

#include "core/control/control_config.hpp"
#include "core/control/control_step.hpp"
#include "core/link/link_sender.hpp"
#include "core/link/messages.hpp"
#include "core/plants/plant_runtime.hpp"
#include "targets/run_cycle.hpp"
#include "targets/fault_host/fault_flags.hpp"
#include "targets/fault_host/host_ports.hpp"
#include "targets/fault_host/lockstep.hpp"

namespace imb::fault {

template <imbrt::PlantProfile P, class Actor, class Ve, class Fallback>
class InProcessController {
 public:
  InProcessController(const Actor& actor, const Ve& ve, const Fallback& fallback, const imbrt::ControlConfigT<P>& cfg,
                      EpisodeResult& r)
      : step_(actor, ve, fallback, cfg), r_(r) {}

  void start(imbrt::Tick now) {
    sensor_link_.start(kSensorSession);
    port_.connect(encode_wire_frame(sensor_link_, imbrt::link::HelloMsg{}));
    step_.reset(now);
  }
  bool before_period(int, imbrt::Tick) { return true; }
  WireFrame encode(const imbrt::link::SensorSampleMsg& m) { return encode_wire_frame(sensor_link_, m); }

  [[gnu::noinline]] std::optional<PeriodOutcome<P>> period(int, SimClock& clock, const SensorEmission<P>& e, LinkDelivery&& d,
                                         LossyActuatorPort& actuator) {
    port_.deliver(std::move(d.frames));
    const std::uint32_t unacked_before = step_.health().commands_unacknowledged;
    const imbrt::StepOutputT<P> out = imbrt::hal::run_cycle<P>(clock, port_, step_, actuator, telemetry_);
    for (int i = 0; i < port_.frames_bad(); ++i) step_.count_frame_bad();
    for (int i = 0; i < port_.frames_out_of_order(); ++i) step_.count_frame_out_of_order();

    if (!std::isfinite(out.command)) ++r_.nonfinite_commands;
    const std::uint32_t sample_faults = e.faults | d.faults;
    const bool flagged = out.verdict != imbrt::Verdict::good || port_.frames_bad() > 0 ||
                         port_.frames_out_of_order() > 0;
    if (sample_faults != 0) {
      ++r_.faults_injected;
      if (flagged) ++r_.faults_detected;
    } else if (flagged) {
      ++r_.false_alarms;
    }
    if (actuator.last_lost()) {
      ++r_.faults_injected;
      if (step_.health().commands_unacknowledged != unacked_before) ++r_.faults_detected;
    }
    return PeriodOutcome<P>{out.command, out.estimate, out.mode, out.verdict, actuator.last_lost()};
  }
  const imbrt::HealthRecord& health() const { return step_.health(); }

 private:
  imbrt::ControlStepT<P, Actor, Ve, Fallback> step_;
  EpisodeResult& r_;
  LinkSensorPort<P> port_;
  imbrt::link::LinkSender sensor_link_;
  LastRecordTelemetry<P> telemetry_;
};

// One in-process episode of plant P simulated by Sim.
template <class Sim, imbrt::PlantProfile P, class Actor, class Ve, class Fallback>
  requires LockstepPlant<Sim, P>
EpisodeResult run_episode_with(const Actor& actor, const Ve& ve, const Fallback& fallback,
                               const imbrt::ControlConfigT<P>& cfg, const Scenario& scenario,
                               const EpisodeOptions& opt, std::vector<TracePoint>* trace = nullptr) {
  EpisodeResult r;
  InProcessController<P, Actor, Ve, Fallback> ctl(actor, ve, fallback, cfg, r);
  const LockstepOptions lo{opt.seed, opt.steps, opt.start_tick, cfg.period_ticks};
  const LockstepOutcome o = run_lockstep<P, Sim>(scenario, lo, ctl, trace);
  r.steps = o.steps;
  r.survived = o.survived;
  r.worst = o.worst;
  r.health = ctl.health();
  return r;
}

template <class Sim, imbrt::PlantProfile P, class S, template <class, int, int, imbrt::Activation> class L>
  requires LockstepPlant<Sim, P>
EpisodeResult run_episode(const imbrt::PlantNetworks<P, S, L>& nets, const imbrt::ControlConfigT<P>& cfg,
                          const Scenario& scenario, const EpisodeOptions& opt,
                          std::vector<TracePoint>* trace = nullptr) {
  return run_episode_with<Sim>(nets.actor, nets.ve, nets.fallback, cfg, scenario, opt, trace);
}

}  // namespace imb::fault
