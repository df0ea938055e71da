#pragma once
// The one lockstep episode loop, shared by the in-process target
// (episode_runner.hpp) and host-in-the-loop (targets/hil/hil_episode.hpp),
// generic over the plant: a profile (core/plants/plant_profile.hpp) and its
// simulation with its episode monitor (sim/plant_sim.hpp,
// sim/episode_monitor.hpp). It owns what both sides share: the plant and its
// reset, the seed streams, the sensor and downlink injectors, the actuator,
// the clock, the trace, the worst-case values and survival. Per period:
//   the true state through the sensor injector (at the period's tick) →
//   a SENSOR_SAMPLE frame (the controller's sender) → the downlink injector →
//   the controller's period (in process: the control step; under HIL: the
//   device over the link), which writes the actuator → the plant steps with
//   what the actuator applies → the monitor judges the new state.
// Seed streams of an episode seed (derive_seed): 0 plant reset, 1 sensor,
// 2 downlink, 3 actuator (4: HIL's uplink), so a scenario's faults are the
// same faults in process and under HIL.
#include <optional>
#include <span>
#include <random>
#include <vector>

#include "core/base/tick.hpp"
#include "core/control/failsafe.hpp"
#include "core/control/validator.hpp"
#include "core/link/messages.hpp"
#include "core/plants/plant_profile.hpp"
#include "sim/episode_monitor.hpp"
#include "sim/plant_sim.hpp"
#include "targets/fault_host/episode.hpp"
#include "targets/fault_host/host_ports.hpp"
#include "targets/fault_host/link_injector.hpp"
#include "targets/fault_host/scenario.hpp"
#include "targets/fault_host/sensor_injector.hpp"
#include "targets/fault_host/wire_frame.hpp"

namespace imb::fault {

// A simulation the lockstep loop runs for profile P.
template <class Sim, class P>
concept LockstepPlant = imbrt::PlantProfile<P> && plant::SimulationOf<Sim, P> && plant::MonitoredSimulation<Sim>;

struct LockstepOptions {
  std::uint64_t seed = 1;
  int steps = 2000;
  imbrt::Tick start_tick = 0xFFF00000u;
  std::uint32_t period_ticks = 0;  // the controller's period (the blob's, or the device's)
};

// What a controller's period returns: the command the controller sent (or
// 0), what it knows of its estimate, and whether the actuator lost it.
template <imbrt::PlantProfile P>
struct PeriodOutcome {
  float command = 0;
  typename P::State estimate{};
  imbrt::Mode mode = imbrt::Mode::nominal;
  imbrt::Verdict verdict = imbrt::Verdict::missing;
  bool actuator_lost = false;
};

struct LockstepOutcome {
  int steps = 0;
  bool survived = false;
  std::vector<double> worst;
};

// The parts of one episode both sides see, seeded from the episode seed.
template <imbrt::PlantProfile P, class Sim>
  requires LockstepPlant<Sim, P>
struct LockstepRig {
  static typename Sim::Params params_for(int steps) {
    typename Sim::Params p;
    p.max_steps = steps;
    return p;
  }
  LockstepRig(const Scenario& sc, const LockstepOptions& o)
      : sim(params_for(o.steps)), monitor(sim.params()), sensor(sc.sensor, derive_seed(o.seed, 1)),
        downlink(sc.link, derive_seed(o.seed, 2)), actuator(sc.actuator.loss_probability, derive_seed(o.seed, 3)),
        clock(o.start_tick) {
    std::mt19937_64 reset_rng(derive_seed(o.seed, 0));
    sim.reset(reset_rng);
  }
  Sim sim;
  typename Sim::Monitor monitor;
  SensorInjector<P> sensor;
  LinkInjector downlink;
  LossyActuatorPort actuator;
  SimClock clock;
};

// Appends one step to a trace (out of line: the loop stays small).
void push_trace(std::vector<TracePoint>& trace, int step, std::span<const double> truth, std::span<const float> estimate,
                std::uint32_t faults, imbrt::Mode mode, imbrt::Verdict verdict, float command);

// Controller:
//   bool before_period(int k, Tick now)          false ends the episode (an error)
//   WireFrame encode(const SensorSampleMsg&)     the sample's frame, by the controller's sender
//   std::optional<PeriodOutcome<P>> period(int k, SimClock& clock, const SensorEmission<P>&,
//                                          LinkDelivery&&, LossyActuatorPort&)
//                                                 empty ends the episode (an error)
template <imbrt::PlantProfile P, class Sim, class Controller>
  requires LockstepPlant<Sim, P>
LockstepOutcome run_lockstep(const Scenario& sc, const LockstepOptions& o, Controller& ctl,
                             std::vector<TracePoint>* trace = nullptr) {
  require_sized_for(sc, channel_names_of<P>());
  LockstepRig<P, Sim> rig(sc, o);
  ctl.start(rig.clock.now());
  LockstepOutcome out;
  if (trace) trace->clear();
  for (int k = 0; k < o.steps; ++k) {
    const imbrt::Tick now = rig.clock.now();
    if (!ctl.before_period(k, now)) break;
    const typename Sim::State truth = rig.sim.state();
    const SensorEmission<P> e = rig.sensor.emit(k, plant::runtime_state<P, Sim>(truth), now);
    std::optional<WireFrame> frame;
    if (e.sent) {
      imbrt::link::SensorSampleMsg sample;
      sample.stamp = e.stamp;
      sample.value = wire_sample<P>(e.value);
      frame = ctl.encode(sample);
    }
    LinkDelivery d = rig.downlink.transmit(frame);
    const std::uint32_t sample_faults = e.faults | d.faults;
    const std::optional<PeriodOutcome<P>> p = ctl.period(k, rig.clock, e, std::move(d), rig.actuator);
    if (!p) break;
    if (trace) {
      const auto observed = Sim::observe(truth);
      push_trace(*trace, k, observed, p->estimate, sample_faults | (p->actuator_lost ? kActuatorLost : 0u), p->mode,
                 p->verdict, p->command);
    }
    const plant::StepResult sr = rig.sim.step(rig.actuator.applied());
    rig.clock.advance(o.period_ticks);
    out.steps = k + 1;
    if (rig.monitor.failed(sr, rig.sim.state())) break;
  }
  out.survived = out.steps == o.steps && rig.monitor.survived();
  out.worst.assign(rig.monitor.worst().begin(), rig.monitor.worst().end());
  return out;
}

}  // namespace imb::fault
