// The plant-independent parts of the campaign (campaign_run.hpp runs it for
// a plant): a cell's totals, the scenarios of the command line, the sweep's
// and the plot's scenarios, and the longest bridged blackout.
#include <algorithm>
#include <stdexcept>
#include <string>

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
  if (worst.size() < r.worst.size()) worst.resize(r.worst.size(), 0.0);
  for (std::size_t i = 0; i < r.worst.size(); ++i) worst[i] = std::max(worst[i], r.worst[i]);
  injected += r.faults_injected;
  detected += r.faults_detected;
  false_alarms += r.false_alarms;
  fallback_activations += r.health.fallback_activations;
  safe_stops += r.health.safe_stop_activations;
  sanitised += r.health.commands_sanitised;
  nonfinite_commands += r.nonfinite_commands;
}

fault::Scenario single_blackout(int length) {
  fault::Scenario s;
  s.name = "single_blackout_" + std::to_string(length);
  s.sensor.blackout = {kSweepBlackoutFirst, length, 0};
  return s;
}

fault::Scenario plot_scenario(const std::vector<fault::Scenario>& scenarios) {
  fault::Scenario plot_sc;
  plot_sc.name = "blackout_025";
  plot_sc.sensor.blackout = {100, 25, 200};
  for (const auto& sc : scenarios)
    if (sc.name == "blackout_025") plot_sc = sc;
  return plot_sc;
}

int longest_bridged(const std::vector<int>& lengths, const std::vector<SweepPoint>& sweep) {
  int longest = 0;
  for (int length : lengths) {
    const auto it = std::find_if(sweep.begin(), sweep.end(), [&](const SweepPoint& p) {
      return p.length == length && p.variant == "bridge-only";
    });
    if (it == sweep.end() || it->stats.survival() < 0.95) break;
    longest = length;
  }
  return longest;
}

// A scenario's name keys its rows in every table, so two of one name are refused:
// the same --scenario twice is a usage error; two files of one name are refused
// files (1), named both, as it takes reading them to know (docs/cli.md).
std::vector<fault::Scenario> load_scenarios(const std::vector<std::string>& scenario_files,
                                            const fault::ChannelNames& channels, const std::string& default_set) {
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
  if (files.empty()) files = {default_set};
  for (const auto& f : files) {
    // A set file lists scenarios; anything else is one scenario.
    if (f.size() >= 9 && f.compare(f.size() - 9, 9, "_set.toml") == 0) {
      for (const auto& g : fault::load_scenario_set(f)) add(fault::load_scenario(g, channels), f);
    } else {
      add(fault::load_scenario(f, channels), "");
    }
  }
  return scenarios;
}

}  // namespace imb::campaign
