#pragma once
// `imb report`'s checkpoint section, for runs made with eval.every > 0
// (checkpoints.csv): real environment steps until a checkpoint's noise-free
// test reached a mean return, per seed, for the run's shipped blob (best.imb
// as it was then) and for its learner (final.imb as it was then), and each
// variant's steps against a baseline's on the same seed.
#include <cstdint>
#include <optional>
#include <ostream>
#include <string>
#include <vector>

#include "tools/common/atomic_file.hpp"
#include "tools/experiments/report_plant.hpp"
#include "tools/experiments/run_folder.hpp"

namespace imb {

// The first checkpoint at which the blob's mean test return was >= level.
struct TestReach {
  std::optional<int> episode;
  std::optional<std::int64_t> real_steps;
};
enum class TestedBlob { best, learner };
TestReach first_test_reach(const std::vector<CheckpointRow>& rows, TestedBlob blob, double level);

// The section (nothing when no run has checkpoints or the plant has no test
// levels), its CSV (checkpoint_reach.csv) and the plot data and script
// (curve_test_*.dat, test_returns.gp → test_returns.png). Variants in the
// order of `order` (the report's), then any others as they first appear in runs.
void write_checkpoint_markdown(std::ostream& out, const ReportPlant& plant, const std::vector<RunFolder>& runs,
                               const std::string& baseline = "ddpg", const std::vector<std::string>& order = {});
void write_checkpoint_csv(std::ostream& out, const ReportPlant& plant, const std::vector<RunFolder>& runs,
                          const std::string& baseline = "ddpg", const std::vector<std::string>& order = {});
bool has_checkpoints(const ReportPlant& plant, const std::vector<RunFolder>& runs);
// Stages the data and test_returns.gp; the PNG's name as the script writes it is png_name.
void stage_checkpoint_plot(StagedFiles& files, const std::string& title, const ReportPlant& plant,
                           const std::vector<RunFolder>& runs, const std::vector<std::string>& order = {});
std::string checkpoint_plot_script(const std::string& title, const ReportPlant& plant,
                                   const std::vector<RunFolder>& runs, const std::string& png_name,
                                   const std::vector<std::string>& order = {});
inline const char kTestReturnsPng[] = "test_returns.png";

}  // namespace imb
