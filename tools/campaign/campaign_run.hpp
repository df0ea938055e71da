#pragma once
// The campaign for one plant: run_campaign<Profile, Sim>(opt) — the blob
// (refused unless it is for this plant), the scenario matrix, the blackout
// sweep and the traced blackout, all through the one lockstep loop
// (targets/fault_host/lockstep.hpp). Episodes of one (scenario, strategy)
// cell use seeds episode_seed(seed, episode), the same for every strategy:
// the strategies face identical fault patterns and resets. A plant
// registry instantiates it per plant (campaign_runner.cpp does, for the
// host's plant).
#include <algorithm>
#include <cstdio>
#include <cstring>
#include <memory>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "core/blob/blob_reader.hpp"
#include "core/control/strategy.hpp"
#include "core/nn/fixed16.hpp"
#include "core/plants/plant_runtime.hpp"
#include "targets/fault_host/episode.hpp"
#include "targets/fault_host/lockstep.hpp"
#include "tools/blob/blob_codec.hpp"
#include "tools/blob/plant_check.hpp"
#include "tools/campaign/campaign.hpp"
#include "tools/campaign/runtime_overrides.hpp"

namespace imb::campaign {

// What the reports say of plant P simulated by Sim.
template <imbrt::PlantProfile P, class Sim>
  requires fault::LockstepPlant<Sim, P>
[[gnu::noinline]] PlantReport plant_report() {
  using Monitor = typename Sim::Monitor;
  PlantReport r;
  r.plant_id = P::kPlantId;
  r.period_seconds = P::kControlPeriodUs / 1e6;
  r.channels = fault::channel_names_of<P>();
  for (const plant::ReportedValue& v : Monitor::kReported) r.reported.push_back({v.csv, v.label, v.unit, v.md_decimals});
  for (const plant::PlotChannel& c : Monitor::kPlotChannels) r.plotted.push_back({c.index, c.unit});
  r.survival = Monitor::kSurvival;
  return r;
}

namespace run_detail {

template <class Sim, class Nets, class Config>
CellStats run_cell(const Nets& nets, const Config& cfg, const fault::Scenario& sc, const std::string& label,
                   int episodes, const CampaignOptions& opt) {
  CellStats c;
  c.scenario = sc.name;
  c.strategy = label;
  for (int e = 0; e < episodes; ++e) {
    fault::EpisodeOptions eo;
    eo.seed = episode_seed(opt.seed, e);
    eo.steps = opt.steps;
    c.add(fault::run_episode<Sim>(nets, cfg, sc, eo));
  }
  return c;
}

// The blackout sweep: "bridge-only" lets the VE dead-reckon through the whole
// blackout (horizon beyond it); "ve-bridging" is the runtime as configured
// (blob horizon, then fallback, then safe stop); "hold-last" the baseline.
template <class Sim, class Nets, class Config>
void run_sweep(const Nets& nets, const Config& base, const CampaignOptions& opt, CampaignResult& r) {
  const int sweep_episodes = opt.sweep_episodes > 0 ? opt.sweep_episodes : opt.episodes;
  for (int length : opt.sweep_lengths) {
    const fault::Scenario sc = single_blackout(length);
    Config bridge_only = imbrt::apply_strategy(base, imbrt::Strategy::ve_bridging);
    bridge_only.failsafe.bridge_horizon_ticks = static_cast<std::uint32_t>(length + 1) * base.period_ticks;
    bridge_only.failsafe.stop_horizon_ticks = static_cast<std::uint32_t>(length + 2) * base.period_ticks;
    const std::pair<std::string, Config> variants[] = {
        {"bridge-only", bridge_only},
        {"ve-bridging", imbrt::apply_strategy(base, imbrt::Strategy::ve_bridging)},
        {"hold-last", imbrt::apply_strategy(base, imbrt::Strategy::hold_last)}};
    for (const auto& [name, cfg] : variants) {
      SweepPoint p;
      p.length = length;
      p.variant = name;
      p.stats = run_cell<Sim>(nets, cfg, sc, name, sweep_episodes, opt);
      std::fprintf(stderr, "imb campaign: sweep blackout %3d steps %-12s survival %5.1f %%\n", length,
                   name.c_str(), 100.0 * p.stats.survival());
      r.sweep.push_back(std::move(p));
    }
  }
  r.longest_bridged = longest_bridged(opt.sweep_lengths, r.sweep);
}

template <imbrt::PlantProfile P, class Sim, class S>
void run_all(const std::vector<std::uint8_t>& bytes, const CampaignOptions& opt, CampaignResult& r) {
  auto nets = std::make_unique<imbrt::PlantNetworks<P, S>>();
  const imbrt::Status st = imbrt::load_plant_networks(std::as_bytes(std::span(bytes)), *nets);
  if (st != imbrt::Status::ok)
    throw std::runtime_error("cannot load actor + VE + fallback from " + opt.blob_path + ": " + imbrt::to_string(st));
  r.blob.bridge_horizon_steps = nets->metadata.bridge_horizon_steps;
  r.blob.control_period_us = nets->metadata.control_period_us;
  r.blob.provenance.assign(nets->metadata.provenance.data(),
                           strnlen(nets->metadata.provenance.data(), nets->metadata.provenance.size()));

  using Config = imbrt::ControlConfigT<P>;
  Config base = imbrt::configure_from_blob(Config{}, nets->metadata);
  if (!opt.runtime_path.empty()) base = load_runtime_overrides<P>(opt.runtime_path, base);
  r.configured_bridge_steps =
      static_cast<int>(base.failsafe.bridge_horizon_ticks / std::max<std::uint32_t>(1, base.period_ticks));

  const std::size_t total = r.scenarios.size() * opt.strategies.size();
  std::size_t done = 0;
  for (const auto& sc : r.scenarios) {
    for (imbrt::Strategy strategy : opt.strategies) {
      CellStats c = run_cell<Sim>(*nets, imbrt::apply_strategy(base, strategy), sc, imbrt::to_string(strategy),
                                  opt.episodes, opt);
      ++done;
      std::fprintf(stderr, "imb campaign: [%zu/%zu] %-20s %-13s survival %5.1f %%\n", done, total,
                   sc.name.c_str(), c.strategy.c_str(), 100.0 * c.survival());
      r.cells.push_back(std::move(c));
    }
  }
  run_sweep<Sim>(*nets, base, opt, r);

  // The traced blackout: the first episode that survives, else the last tried.
  const fault::Scenario plot_sc = plot_scenario(r.scenarios);
  r.plot_scenario = plot_sc.name;
  r.plot_blackout_first = static_cast<int>(plot_sc.sensor.blackout.first);
  r.plot_blackout_length = static_cast<int>(plot_sc.sensor.blackout.length);
  const Config ours = imbrt::apply_strategy(base, imbrt::Strategy::ve_bridging);
  for (int e = 0; e < std::max(1, opt.episodes); ++e) {
    fault::EpisodeOptions eo;
    eo.seed = episode_seed(opt.seed, e);
    eo.steps = opt.steps;
    const fault::EpisodeResult res = fault::run_episode<Sim>(*nets, ours, plot_sc, eo, &r.plot_trace);
    if (res.survived) break;
  }
}

}  // namespace run_detail

// The campaign of `opt` for plant P simulated by Sim; the scenarios are read
// for P's channels (none given: `default_set`).
template <imbrt::PlantProfile P, class Sim>
  requires fault::LockstepPlant<Sim, P>
CampaignResult run_campaign(const CampaignOptions& opt, const std::string& default_set) {
  validate_options(opt);
  CampaignResult r;
  r.plant = plant_report<P, Sim>();
  r.scenarios = load_scenarios(opt.scenario_files, r.plant.channels, default_set);

  const std::vector<std::uint8_t> bytes = read_file(opt.blob_path);
  imbrt::BlobView view;
  const imbrt::Status st = imbrt::parse_blob(std::as_bytes(std::span(bytes)), view);
  if (st != imbrt::Status::ok) throw std::runtime_error(opt.blob_path + ": invalid blob: " + imbrt::to_string(st));
  require_plant(view.metadata, opt.blob_path, identity_of<P>());
  if (view.number_type == imbrt::NumberType::float32) {
    r.blob.number_type = "float32";
    run_detail::run_all<P, Sim, float>(bytes, opt, r);
  } else {
    r.blob.number_type = "fixed16";
    run_detail::run_all<P, Sim, imbrt::Fixed16>(bytes, opt, r);
  }
  return r;
}

}  // namespace imb::campaign
