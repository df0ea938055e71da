#pragma once
// One complete `imb train` run into a run folder: train, write every file.
#include <filesystem>
#include <string>

#include "tools/train/run_output.hpp"
#include "tools/train/train_config.hpp"

namespace imb::train {

struct RunOptions {
  std::filesystem::path out_dir;
  std::string config_file;  // as given on the command line ("" = none)
  bool progress = true;     // live progress on stderr
};

// What one run returns to its caller (the run folder's summary.json, as the
// harness reads it, is imb::RunSummary in tools/experiments/run_folder.hpp).
struct TrainingResult {
  double final_avg40 = 0;
  double best_avg40 = 0;
  int real_episodes = 0;
  int sim_episodes = 0;
  double wall_s = 0;
  FinalEval eval;  // the end-of-run test of best.imb and final.imb
};

TrainingResult run_training(const ResolvedConfig& cfg, const RunOptions& opt);

}  // namespace imb::train
