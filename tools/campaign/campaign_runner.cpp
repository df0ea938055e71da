// The campaign matrix, the blackout sweep and the traced blackout. Episodes
// of one (scenario, strategy) cell use seeds seed·1e6 + episode, the same for
// every strategy: the strategies face identical fault patterns and resets.
#include <algorithm>
#include <cstdio>
#include <memory>
#include <stdexcept>
#include <utility>

#include "core/blob/blob_reader.hpp"
#include "core/plants/cartpole/runtime.hpp"
#include "core/nn/fixed16.hpp"
#include "tools/blob/blob_codec.hpp"
#include "tools/blob/plant_check.hpp"
#include "tools/campaign/campaign.hpp"
#include "tools/common/cli_error.hpp"

namespace imb::campaign {

void CellStats::add(const fault::EpisodeResult& r) {
  ++episodes;
  if (r.survived) {
    ++survived;
  } else {
    steps_to_failure_sum += r.steps;
  }
  worst_theta = std::max(worst_theta, r.worst_theta);
  worst_x = std::max(worst_x, r.worst_x);
  injected += r.faults_injected;
  detected += r.faults_detected;
  false_alarms += r.false_alarms;
  fallback_activations += r.health.fallback_activations;
  safe_stops += r.health.safe_stop_activations;
  sanitised += r.health.commands_sanitised;
  nonfinite_commands += r.nonfinite_commands;
}

namespace {

fault::Scenario single_blackout(int length) {
  fault::Scenario s;
  s.name = "single_blackout_" + std::to_string(length);
  s.sensor.blackout = {kSweepBlackoutFirst, length, 0};
  return s;
}

template <class S>
CellStats run_cell(const imbrt::CartpoleNetworks<S>& nets, const imbrt::cartpole::ControlConfig& cfg,
                   const fault::Scenario& sc, const std::string& label, int episodes, const CampaignOptions& opt) {
  CellStats c;
  c.scenario = sc.name;
  c.strategy = label;
  for (int e = 0; e < episodes; ++e) {
    fault::EpisodeOptions eo;
    eo.seed = episode_seed(opt.seed, e);
    eo.steps = opt.steps;
    c.add(fault::run_episode(nets, cfg, sc, eo));
  }
  return c;
}

template <class S>
void run_all(const std::vector<std::uint8_t>& bytes, const CampaignOptions& opt, CampaignResult& r) {
  auto nets = std::make_unique<imbrt::CartpoleNetworks<S>>();
  const imbrt::Status st = imbrt::load_cartpole_networks<S>(std::as_bytes(std::span(bytes)), *nets);
  if (st != imbrt::Status::ok)
    throw std::runtime_error("cannot load actor + VE + fallback from " + opt.blob_path + ": " + imbrt::to_string(st));
  r.blob.bridge_horizon_steps = nets->metadata.bridge_horizon_steps;
  r.blob.control_period_us = nets->metadata.control_period_us;
  r.blob.provenance.assign(nets->metadata.provenance.data(),
                           strnlen(nets->metadata.provenance.data(), nets->metadata.provenance.size()));

  imbrt::cartpole::ControlConfig base = imbrt::configure_from_blob(imbrt::cartpole::ControlConfig{}, nets->metadata);
  if (!opt.runtime_path.empty()) base = load_runtime_overrides(opt.runtime_path, base);
  r.base_config = base;

  const std::size_t total = r.scenarios.size() * opt.strategies.size();
  std::size_t done = 0;
  for (const auto& sc : r.scenarios) {
    for (imbrt::Strategy strategy : opt.strategies) {
      CellStats c = run_cell(*nets, imbrt::apply_strategy(base, strategy), sc, imbrt::to_string(strategy),
                             opt.episodes, opt);
      ++done;
      std::fprintf(stderr, "imb campaign: [%zu/%zu] %-20s %-13s survival %5.1f %%\n", done, total,
                   sc.name.c_str(), c.strategy.c_str(), 100.0 * c.survival());
      r.cells.push_back(std::move(c));
    }
  }

  // Sweep: one blackout per episode. "bridge-only" lets the VE dead-reckon
  // through the whole blackout (horizon beyond it); "ve-bridging" is the
  // runtime as configured (blob horizon, then fallback, then safe stop).
  const int sweep_episodes = opt.sweep_episodes > 0 ? opt.sweep_episodes : opt.episodes;
  for (int length : opt.sweep_lengths) {
    const fault::Scenario sc = single_blackout(length);
    imbrt::cartpole::ControlConfig bridge_only = imbrt::apply_strategy(base, imbrt::Strategy::ve_bridging);
    bridge_only.failsafe.bridge_horizon_ticks = static_cast<std::uint32_t>(length + 1) * base.period_ticks;
    bridge_only.failsafe.stop_horizon_ticks = static_cast<std::uint32_t>(length + 2) * base.period_ticks;
    const std::pair<std::string, imbrt::cartpole::ControlConfig> variants[] = {
        {"bridge-only", bridge_only},
        {"ve-bridging", imbrt::apply_strategy(base, imbrt::Strategy::ve_bridging)},
        {"hold-last", imbrt::apply_strategy(base, imbrt::Strategy::hold_last)}};
    for (const auto& [name, cfg] : variants) {
      SweepPoint p;
      p.length = length;
      p.variant = name;
      p.stats = run_cell(*nets, cfg, sc, name, sweep_episodes, opt);
      std::fprintf(stderr, "imb campaign: sweep blackout %3d steps %-12s survival %5.1f %%\n", length,
                   name.c_str(), 100.0 * p.stats.survival());
      r.sweep.push_back(std::move(p));
    }
  }
  // Longest length such that it and every shorter swept length are bridged at ≥ 95 %.
  r.longest_bridged = 0;
  for (int length : opt.sweep_lengths) {
    const auto it = std::find_if(r.sweep.begin(), r.sweep.end(), [&](const SweepPoint& p) {
      return p.length == length && p.variant == "bridge-only";
    });
    if (it == r.sweep.end() || it->stats.survival() < 0.95) break;
    r.longest_bridged = length;
  }

  // The traced blackout: the 25-step blackout scenario (or a generated one),
  // the first episode that survives, else episode 0.
  fault::Scenario plot_sc;
  plot_sc.name = "blackout_025";
  plot_sc.sensor.blackout = {100, 25, 200};
  for (const auto& sc : r.scenarios)
    if (sc.name == "blackout_025") plot_sc = sc;
  r.plot_scenario = plot_sc.name;
  r.plot_blackout_first = static_cast<int>(plot_sc.sensor.blackout.first);
  r.plot_blackout_length = static_cast<int>(plot_sc.sensor.blackout.length);
  const imbrt::cartpole::ControlConfig ours = imbrt::apply_strategy(base, imbrt::Strategy::ve_bridging);
  for (int e = 0; e < std::max(1, opt.episodes); ++e) {
    fault::EpisodeOptions eo;
    eo.seed = episode_seed(opt.seed, e);
    eo.steps = opt.steps;
    const fault::EpisodeResult res = fault::run_episode(*nets, ours, plot_sc, eo, &r.plot_trace);
    if (res.survived) break;
  }
}

}  // namespace

// A scenario's name keys its rows in every table, so two of one name are refused:
// the same --scenario twice is a usage error; two files of one name are refused
// files (1), named both, as it takes reading them to know (docs/cli.md).
std::vector<fault::Scenario> load_scenarios(const std::vector<std::string>& scenario_files) {
  for (auto f = scenario_files.begin(); f != scenario_files.end(); ++f)
    if (std::find(scenario_files.begin(), f, *f) != f) throw cli::UsageError("--scenario " + *f + " is given twice");
  std::vector<fault::Scenario> scenarios;
  std::vector<std::string> listed_by;  // per scenario: the set file that listed it, or "" (the command line)
  const auto add = [&](fault::Scenario s, const std::string& set) {
    for (std::size_t i = 0; i < scenarios.size(); ++i) {
      if (scenarios[i].name != s.name) continue;
      if (!set.empty() && listed_by[i] == set)
        throw std::runtime_error(set + ": lists two scenarios named '" + s.name + "' (" + scenarios[i].source +
                                 " and " + s.source + "); a name is a row of every table");
      throw std::runtime_error(s.source + ": scenario name '" + s.name + "' is taken already by " +
                               scenarios[i].source + "; a name is a row of every table (rename one: its `name` key)");
    }
    scenarios.push_back(std::move(s));
    listed_by.push_back(set);
  };
  std::vector<std::string> files = scenario_files;
  if (files.empty()) files = {std::string(IMBRT_SCENARIO_DIR) + "/default_set.toml"};
  for (const auto& f : files) {
    // A set file lists scenarios; anything else is one scenario.
    if (f.size() >= 9 && f.compare(f.size() - 9, 9, "_set.toml") == 0) {
      for (const auto& g : fault::load_scenario_set(f)) add(fault::load_scenario(g), f);
    } else {
      add(fault::load_scenario(f), "");
    }
  }
  return scenarios;
}

CampaignResult run_campaign(const CampaignOptions& opt) {
  validate_options(opt);
  CampaignResult r;
  r.scenarios = load_scenarios(opt.scenario_files);

  const std::vector<std::uint8_t> bytes = read_file(opt.blob_path);
  imbrt::BlobView view;
  const imbrt::Status st = imbrt::parse_blob(std::as_bytes(std::span(bytes)), view);
  if (st != imbrt::Status::ok) throw std::runtime_error(opt.blob_path + ": invalid blob: " + imbrt::to_string(st));
  require_plant(view.metadata, opt.blob_path);
  if (view.number_type == imbrt::NumberType::float32) {
    r.blob.number_type = "float32";
    run_all<float>(bytes, opt, r);
  } else {
    r.blob.number_type = "fixed16";
    run_all<imbrt::Fixed16>(bytes, opt, r);
  }
  return r;
}

}  // namespace imb::campaign
