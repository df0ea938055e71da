#pragma once
// What `imb report` says about the runs' plant, from its task's optional
// `Report` (sim/plant_sim.hpp): its name, what avg40 averages, the levels
// its tables track, the words and the reference it prints, its plot range.
// The report never names a plant; it selects one by the runs' plant_id.
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "tools/experiments/run_folder.hpp"

namespace imb {

struct ReportPlantMark {
  double episode = 0, level = 0;
  std::string label;
  bool filled = true;
};

struct ReportPlant {
  std::string id, name;
  bool measures_return = false;  // avg40 averages returns; else episode lengths (steps)
  std::vector<int> levels;       // avg40 levels of the reach tables
  std::vector<int> test_levels;  // checkpoint tests' mean-return levels (checkpoints.csv)
  std::string survived = "survived";
  bool has_position = false;
  std::string reference;         // empty: none
  std::vector<ReportPlantMark> marks;
  std::optional<std::pair<double, double>> plot_range;  // empty: gnuplot's automatic range
  // The measure avg40 averages, of one real episode.
  double measure(const EpisodeRow& r) const { return measures_return ? r.reward : r.steps; }
};

// The facts of a registered plant; plants::UnknownPlant for another id.
ReportPlant report_plant(const std::string& plant_id);

// The one plant of `runs` (their config.toml's plant.id); a RunFolderError
// naming two runs when they are of different plants.
std::string plant_of_runs(const std::vector<RunFolder>& runs);

}  // namespace imb
