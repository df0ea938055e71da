#pragma once
// `imb campaign`: scenarios × episodes × strategies on the fault-injection
// host target, plus a blackout-length sweep and one traced blackout. Generic
// over the plant: run_campaign<Profile, Sim> (campaign_run.hpp); the results
// carry what the reports need to know of the plant (PlantReport).
#include <cstdint>
#include <string>
#include <vector>

#include "core/control/strategy.hpp"
#include "targets/fault_host/episode.hpp"
#include "targets/fault_host/scenario.hpp"

namespace imb::campaign {

// Limits of the options (the command line refuses anything outside them).
inline constexpr int kMaxEpisodes = 1'000'000;
inline constexpr int kMaxSteps = 10'000'000;
inline constexpr int kMaxSweepLength = 100'000;
// The sweep's single blackout starts at this step, and every swept blackout
// must end this many steps before the episode does, so its outcome (recovery
// or failure) is measured rather than assumed.
inline constexpr int kSweepBlackoutFirst = 200;
inline constexpr int kSweepRecoverySteps = 100;

struct CampaignOptions {
  std::string blob_path;
  std::string plant;                        // --plant: the plant the blob must be for; empty: its plant_id
  std::string runtime_path;                 // optional TOML overrides of the control config
  std::vector<std::string> scenario_files;  // empty: the plant's default set (default_scenario_set)
  int episodes = 100;
  int steps = 2000;
  std::uint64_t seed = 1;
  std::vector<imbrt::Strategy> strategies{imbrt::Strategy::ve_bridging, imbrt::Strategy::hold_last,
                                          imbrt::Strategy::zero_action, imbrt::Strategy::no_detection};
  std::vector<int> sweep_lengths{10, 20, 30, 40, 50, 60, 70, 80, 90, 100, 125, 150, 200, 300};
  int sweep_episodes = 0;  // 0: same as episodes
  std::string out_dir;
  std::string command_line;  // recorded in campaign.md
};

// One (scenario, strategy) cell of the table.
struct CellStats {
  std::string scenario;
  std::string strategy;
  int episodes = 0;
  int survived = 0;
  double steps_to_failure_sum = 0;  // over failed episodes
  std::vector<double> worst;  // the plant's worst-case values (PlantReport::reported), max over episodes
  std::int64_t injected = 0;
  std::int64_t detected = 0;
  std::int64_t false_alarms = 0;
  std::int64_t fallback_activations = 0;
  std::int64_t safe_stops = 0;
  std::int64_t sanitised = 0;
  std::int64_t nonfinite_commands = 0;
  double survival() const { return episodes ? static_cast<double>(survived) / episodes : 0.0; }
  bool any_failed() const { return survived < episodes; }
  double mean_steps_to_failure() const {
    return any_failed() ? steps_to_failure_sum / (episodes - survived) : 0.0;
  }
  void add(const fault::EpisodeResult& r);
};

// One point of the blackout sweep: a single blackout of `length` steps.
struct SweepPoint {
  int length = 0;
  std::string variant;  // "bridge-only", "ve-bridging", "hold-last"
  CellStats stats;
};

struct BlobSummary {
  std::string number_type;
  std::string provenance;
  int bridge_horizon_steps = 0;
  std::uint32_t control_period_us = 0;
};

// What the reports say of the plant, from its profile and its simulation's
// monitor (sim/episode_monitor.hpp): filled by plant_report<P, Sim>().
struct PlantReport {
  std::string plant_id;
  double period_seconds = 0;  // the profile's control period
  std::vector<std::string> channels;  // the runtime's channel names
  struct Reported {
    std::string csv, label, unit;
    int md_decimals = 3;
  };
  std::vector<Reported> reported;  // worst-case values per cell, in order
  struct Plotted {
    int index = 0;  // into channels
    std::string unit;
  };
  std::vector<Plotted> plotted;  // the blackout plot's panels
  std::string survival;          // the survival rule in words
};

struct CampaignResult {
  PlantReport plant;
  BlobSummary blob;
  int configured_bridge_steps = 0;  // the runtime's bridging horizon as configured (blob + overrides)
  std::vector<fault::Scenario> scenarios;
  std::vector<CellStats> cells;
  std::vector<SweepPoint> sweep;
  int longest_bridged = 0;  // longest sweep length with ≥ 95 % bridge-only survival (0: none)
  std::string plot_scenario;
  int plot_blackout_first = 0, plot_blackout_length = 0;
  std::vector<fault::TracePoint> plot_trace;
};

// Throws std::runtime_error naming the option when `opt` is out of range or
// inconsistent (e.g. --steps too short for the sweep's longest blackout).
void validate_options(const CampaignOptions& opt);

// Runs everything for the blob's plant (opt.plant, else the blob's
// plant_id, through the registry: tools/plants/); throws std::runtime_error
// with a clear message on bad input. The generic
// run_campaign<Profile, Sim>(opt, default_set) is in campaign_run.hpp.
CampaignResult run_campaign(const CampaignOptions& opt);

// The registered plant opt's blob is for (campaign_plant reads it): opt.plant,
// else the blob's plant_id; throws std::runtime_error naming the file, the
// blob's plant and the expected one (tools/blob/plant_check.hpp, blob_plant).
std::string campaign_plant(const CampaignOptions& opt);

// A registered plant's channel names (a scenario file's vectors are sized
// and named by them), its scenario folder (the registry's entry:
// tools/plants/plant_entry.hpp, the one owner) and its default set there.
fault::ChannelNames plant_channels(const std::string& plant_id);
std::string plant_scenario_dir(const std::string& plant_id);
std::string default_scenario_set(const std::string& plant_id);

// The same for the default plant (the first registered), for `imb hil`
// until it selects its plant by the blob's plant_id.
fault::ChannelNames host_plant_channels();
std::string host_plant_default_scenarios();

// Episode e of a cell runs with this seed, for every strategy (and `imb hil`).
inline std::uint64_t episode_seed(std::uint64_t seed, int episode) {
  return seed * 1000003ull + static_cast<std::uint64_t>(episode);
}

// The scenarios of --scenario files for a plant of these channels (a
// *_set.toml lists scenario files; none: `default_set`); throws
// std::runtime_error naming the file and key.
std::vector<fault::Scenario> load_scenarios(const std::vector<std::string>& files, const fault::ChannelNames& channels,
                                            const std::string& default_set);

// campaign.csv: one row a (scenario, strategy) cell (also `imb hil`'s).
std::string campaign_csv(const CampaignResult& r);

// The worst-case columns of a markdown table: " | worst <label>" each, and a
// cell's values (also `imb hil`'s).
std::string worst_md_header(const CampaignResult& r);
std::string worst_md_cells(const CampaignResult& r, const CellStats& c);

// Before the run: the output folder can be created and written, and gnuplot
// runs; throws std::runtime_error otherwise, so a bad --out fails in seconds.
void check_outputs_possible(const CampaignOptions& opt);

// campaign.md, campaign.csv, sweep.csv, blackout.dat/.gp/.png in opt.out_dir,
// written under temporary names and renamed together once all are complete.
void write_campaign_outputs(const CampaignOptions& opt, const CampaignResult& r);

// The scenario of the sweep: one blackout of `length` steps.
fault::Scenario single_blackout(int length);
// The traced blackout's scenario: blackout_025 of the run, else one like it.
fault::Scenario plot_scenario(const std::vector<fault::Scenario>& scenarios);
// The longest swept length such that it and every shorter one are bridged at ≥ 95 %.
int longest_bridged(const std::vector<int>& lengths, const std::vector<SweepPoint>& sweep);

}  // namespace imb::campaign
