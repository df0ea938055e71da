#pragma once
// `imb eval`, `imb sweep` and `imb report`: registration (called from
// train_commands.cpp) and the functions behind them, exposed for the tests.
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "tools/experiments/report_plant.hpp"
#include "tools/experiments/run_folder.hpp"
#include "tools/train/blob_eval.hpp"

namespace imb {

void register_eval_command(CLI::App& app, int& exit_code);
void register_sweep_command(CLI::App& app, int& exit_code);
void register_report_command(CLI::App& app, int& exit_code);

// ---- imb eval (the evaluation itself: tools/train/blob_eval.hpp) ---------
// Header "episode,step,<the plant's channels>,<actuator>_<unit>" (e.g.
// episode,step,x,x_dot,theta,theta_dot,force_n), doubles as %.17g.
void write_trace_csv(const std::filesystem::path& file, const EvalResult& r);

// ---- imb sweep ------------------------------------------------------------
inline const std::vector<std::string> kAllVariants{"ddpg", "mb-const", "mb-var", "mb-var-seb", "imb"};

struct SweepOptions {
  std::vector<std::string> variants = kAllVariants;
  std::vector<int> seeds{10, 20, 30, 40, 50, 60};
  int episodes = 500;
  std::filesystem::path out = "runs/sweep";
  int jobs = 0;  // 0: one per online core
  std::string config_file;
  std::vector<std::string> sets;  // forwarded as --set k=v
  bool resume = false;
  bool report = true;  // run the report on `out` when done
  std::string backend = "local";  // local | slurm (docs/sweep.md)
  // Slurm only: resources of each array task (empty: Slurm's default), and
  // whether to wait for the job (else print its id and return).
  int cpus_per_task = 1;
  std::string time, partition, mem;
  bool wait = false;
  double poll_seconds = 5;
};
// Runs every variant × seed as a child `imb train` (local), or submits them as
// one Slurm job array; returns the exit code.
int run_sweep(const SweepOptions& options, const std::filesystem::path& imb_exe);
// `imb sweep --status DIR`: prints each run's state; 0 unless a run failed or was interrupted.
int print_sweep_status(const std::filesystem::path& dir);

// ---- imb report -----------------------------------------------------------
struct CurvePoint {
  double x = 0;     // real-episode index, or cumulative real environment steps
  double mean = 0;  // of avg40_real over the seeds that have this point
  double stddev = 0;  // sample standard deviation (n − 1), 0 for one seed
  int n = 0;
};
struct LevelStats {
  int level = 0;
  int seeds_reaching = 0;
  std::optional<double> median_episodes;    // over the seeds that reach it
  std::optional<double> median_real_steps;
  // Over ALL seeds, a seed that never reached the level counting as +infinity
  // (censored): empty when the median seed did not reach it ("> N").
  std::optional<double> median_all_episodes, median_all_real_steps;
  double episode_fraction = 0;  // share of all real episodes lasting >= level steps
};
struct VariantStats {
  std::string variant;
  std::vector<int> seeds;
  double final_mean = 0, final_std = 0;  // avg40 of the last real episode
  std::vector<LevelStats> levels;        // one per level of the plant (ReportPlant::levels), same order
  std::vector<CurvePoint> by_episode;
  std::vector<CurvePoint> by_real_steps;  // up to the end of the shortest run
  std::vector<std::vector<CurvePoint>> per_seed;  // avg40 by real episode, one per seed
  int max_real_episodes = 0;
  // Mean over real episodes mid_first..window_last (late_first..window_last)
  // of each seed's avg40: mean and min over seeds. The windows are the last
  // four and two fifths of the longest run in the report (101-500, 301-500 of 500).
  int mid_first = 0, late_first = 0, window_last = 0;
  double mid_mean = 0, mid_min = 0, late_mean = 0, late_min = 0;
  double updates_per_real_step = 0;  // over all seeds
  // End-of-run noise-free test of best.imb (seeds that have one).
  int eval_seeds = 0, eval_passed = 0, deployed_seeds = 0;
  double eval_balanced_mean = 0, eval_worst_theta = 0, eval_rms_theta = 0, eval_worst_x = 0;
  double eval_mean_return = 0;  // mean over those seeds of the test's mean return
};
// Groups runs by variant in the trainer's order of variants, then any others
// alphabetically; `step_grid` points on the real-steps axis; the levels and
// the measure are the plant's (the runs' own, in the first form).
std::vector<VariantStats> aggregate_runs(const std::vector<RunFolder>& runs, int step_grid = 200);
std::vector<VariantStats> aggregate_runs(const std::vector<RunFolder>& runs, const ReportPlant& plant,
                                         int step_grid = 200);

// The variants of `stats`, in its order.
std::vector<std::string> variant_names_of(const std::vector<VariantStats>& stats);

struct ReportOptions {
  std::vector<std::filesystem::path> dirs;
  std::filesystem::path out;  // empty: the first of dirs
  std::string title;           // empty: "<the plant's name>: last-40 average of real episodes (mean ± std over seeds)"
  std::string command;        // recorded in report.md
  bool render = true;         // run gnuplot for the PNGs
  bool allow_mixed = false;   // report runs of different commits or configs together
  bool caller_holds_lock = false;  // `out`'s FolderLock is the caller's (imb sweep's), not taken here
};
// Writes report.md, report.csv, the plot data, learning_curves.gp and the PNGs.
// Throws std::runtime_error (RunFolderError for bad folders).
void write_report(const ReportOptions& options);

// The current process's command line ("imb ..."), for provenance.
std::string current_command_line();

}  // namespace imb
