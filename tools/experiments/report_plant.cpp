#include "tools/experiments/report_plant.hpp"

#include "tools/plants/plant_dispatch.hpp"

namespace imb {

namespace {

template <class Array>
std::vector<int> ints(const Array& a) {
  return std::vector<int>(a.begin(), a.end());
}

template <class Task>
ReportPlant facts_of(const std::string& id) {
  ReportPlant f;
  f.id = id;
  f.name = id;
  f.has_position = Task::kHasPosition;
  if constexpr (requires { typename Task::Report; }) {
    using R = typename Task::Report;
    if constexpr (requires { R::kName; }) f.name = R::kName;
    if constexpr (requires { R::kMeasure; }) f.measures_return = std::string(R::kMeasure) == "return";
    if constexpr (requires { R::kLevels; }) f.levels = ints(R::kLevels);
    if constexpr (requires { R::kTestLevels; }) f.test_levels = ints(R::kTestLevels);
    if constexpr (requires { R::kSurvived; }) f.survived = R::kSurvived;
    if constexpr (requires { R::kReference; }) f.reference = R::kReference;
    if constexpr (requires { R::kMarks; })
      for (const auto& m : R::kMarks) f.marks.push_back({m.episode, m.level, m.label, m.filled});
    if constexpr (requires { R::kPlotMin; R::kPlotMax; }) f.plot_range = std::pair{R::kPlotMin, R::kPlotMax};
  }
  return f;
}

}  // namespace

ReportPlant report_plant(const std::string& plant_id) {
  return plants::visit_plant(plant_id, [&]<class P>() { return facts_of<typename P::Task>(plant_id); });
}

std::string plant_of_runs(const std::vector<RunFolder>& runs) {
  if (runs.empty()) return plants::default_plant_id();
  for (const RunFolder& r : runs)
    if (r.plant_id != runs.front().plant_id)
      throw RunFolderError("the runs are of different plants: " + runs.front().dir.string() + " is of " +
                           runs.front().plant_id + ", " + r.dir.string() + " of " + r.plant_id +
                           " (report each plant's runs on their own)");
  return runs.front().plant_id;
}

}  // namespace imb
