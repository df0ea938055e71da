#pragma once
// What the fault campaign and the HIL runner report of one episode of a
// simulated plant, and when the plant survived it: the third part of a plant
// folder's simulation (sim/plant_sim.hpp is the dynamics, the profile the
// runtime's facts). A plant's simulation names its monitor as
// `Sim::Monitor` (sim/<plant>.hpp), a type with:
//
//   Monitor(const Sim::Params&)         one monitor an episode
//   kReported                           the worst-case values reported per cell,
//                                       in order (campaign.csv: worst_<csv>)
//   kPlotChannels                       the runtime channels (profile indices) the
//                                       blackout plot draws, truth vs estimate
//   kSurvival                           the survival rule in words, for reports
//   bool failed(result, state)          after every step (the state after it):
//                                       true ends the episode as a failure;
//                                       updates the worst-case values
//   bool survived()                     after the episode's last step (it ran
//                                       all its steps without failing)
//   const std::array<double, N>& worst() the worst-case values so far
//
// The shared lockstep loop (targets/fault_host/lockstep.hpp) is the one user.
#include <array>
#include <concepts>
#include <cstddef>

#include "sim/plant_sim.hpp"

namespace imb::plant {

// One worst-case value of an episode: its CSV column after "worst_", its
// label in markdown tables and reports, and its decimals there.
struct ReportedValue {
  const char* csv;    // e.g. "abs_theta" → the column worst_abs_theta
  const char* label;  // e.g. "|θ|"
  const char* unit;   // e.g. "rad"
  int md_decimals;    // digits after the point in markdown tables
};

// A channel the blackout plot draws: its index in the runtime's state
// vector, and its unit for the axis label (the name is the profile's).
struct PlotChannel {
  int index;
  const char* unit;
};

template <class M, class Sim>
concept EpisodeMonitor = SimulatedPlant<Sim> &&
    requires(M m, const M& c, const StepResult& r, const typename Sim::State& s, const typename Sim::Params& p) {
      M(p);
      { M::kReported.size() } -> std::convertible_to<std::size_t>;
      { M::kReported[0] } -> std::convertible_to<ReportedValue>;
      { M::kPlotChannels[0] } -> std::convertible_to<PlotChannel>;
      { M::kSurvival } -> std::convertible_to<const char*>;
      { m.failed(r, s) } -> std::same_as<bool>;
      { c.survived() } -> std::same_as<bool>;
      { c.worst() } -> std::same_as<const std::array<double, M::kReported.size()>&>;
    };

// A simulation the campaign can run: it names its monitor.
template <class Sim>
concept MonitoredSimulation = SimulatedPlant<Sim> && requires { typename Sim::Monitor; } &&
                              EpisodeMonitor<typename Sim::Monitor, Sim>;

}  // namespace imb::plant
