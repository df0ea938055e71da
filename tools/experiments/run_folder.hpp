#pragma once
// The one reader of the run folder that `imb train` writes (docs/trainer.md):
//   episodes.csv   one row per episode, real or simulated
//   summary.json   the run's totals and the episodes at which it reached levels
// plus config.toml, final.imb and best.imb, which the report does not read.
// Every parse error names the file and the line, so a damaged run is easy to find.
#include <array>
#include <cstdint>
#include <filesystem>
#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "tools/train/run_folder_format.hpp"

namespace imb {

using train::kReachLevels;  // the levels summary.json "reach" records

// Thrown for any unreadable or malformed run-folder file; what() is
// "<file>:<line>: <problem>" (line omitted when the problem is not on one line).
class RunFolderError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

enum class EpisodeKind { real, sim };
using train::PtMode;  // the trainer's, one vocabulary for writer and reader

struct EpisodeRow {
  int episode = 0;              // count over all episodes, real and simulated (consecutive)
  EpisodeKind kind = EpisodeKind::real;
  int real_index = 0;           // real episodes so far, this one included if real
  int steps = 0;
  double reward = 0;
  double avg40_real = 0;        // mean length of the last ≤40 real episodes
  double sr = 0;                // simulation rate in force
  PtMode pt_mode = PtMode::off;
  double ve_loss = 0;           // NaN when the file has it empty or "nan"
  std::int64_t real_steps_total = 0;
  double wall_s = 0;
};

using train::ReachPoint;

// summary.json as the harness reads it (written by tools/train/run_output.cpp).
struct RunSummary {
  std::string variant;
  int seed = 0;
  int episodes = 0;
  double final_avg40 = 0;
  double best_avg40 = 0;
  std::int64_t real_steps_total = 0;
  int sim_episodes = 0;
  double wall_s = 0;
  std::optional<double> cpu_s;  // absent in runs made before it was recorded
  double steps_per_s = 0;
  std::string config_file;
  std::map<int, ReachPoint> reach;  // keyed by level, for every kReachLevels entry
  // The end-of-run noise-free test (summary.json "final_eval"; absent in older runs).
  std::optional<train::BlobEval> eval_best, eval_final;
  bool deployed = false;  // a blob passed and was deployed
  std::int64_t updates = 0;
};

// One row of checkpoints.csv (train::kCheckpointsHeader): the noise-free
// test of best() and of the learner after real episode real_index.
struct CheckpointRow {
  int real_index = 0;
  std::int64_t real_steps_total = 0;
  int episodes = 0;
  int best_survived = 0, learner_survived = 0;
  double best_mean_return = 0, learner_mean_return = 0;
};

struct RunFolder {
  std::filesystem::path dir;
  std::string plant_id;  // config.toml's plant.id; the default plant when it has none
  RunSummary summary;
  std::vector<EpisodeRow> episodes;
  std::vector<CheckpointRow> checkpoints;  // empty: the run made no checkpoint tests
};

std::vector<EpisodeRow> read_episodes_csv(const std::filesystem::path& file);
RunSummary read_summary_json(const std::filesystem::path& file);
std::vector<CheckpointRow> read_checkpoints_csv(const std::filesystem::path& file);
// config.toml's plant.id (`[plant]` section, key `id`), or the default plant
// when the file or the key is absent (runs from before plants were selectable);
// RunFolderError naming the file and line for a plant that is not registered.
std::string read_plant_id(const std::filesystem::path& config_toml);
// Reads episodes.csv, summary.json, checkpoints.csv (if any) and the plant of `dir`.
RunFolder read_run_folder(const std::filesystem::path& dir);

// What makes `dir` not a finished run of `imb train`, or nullopt when it is
// one: every file a finished run has (train::kFinishedRunFiles) is there, and
// episodes.csv and summary.json read back. The one test of "done" for
// `imb sweep --resume` and `--status`.
std::optional<std::string> finished_run_problem(const std::filesystem::path& dir);

// A run folder is a directory holding an episodes.csv.
bool is_run_folder(const std::filesystem::path& dir);

// Each argument that is a run folder, else the run folders directly inside it
// (one level, hidden ones such as a sweep's .partial-* ignored), sorted by name. Sub-folders without summary.json (unfinished or
// failed runs) are skipped with their path in `skipped`; an argument that is not
// a directory, or holds no run folder at all, is an error.
std::vector<std::filesystem::path> find_run_folders(const std::vector<std::filesystem::path>& args,
                                                    std::vector<std::filesystem::path>& skipped);

// Derived from episodes.csv: the first real episode whose last-40 average is
// ≥ level, or an empty point if none is.
ReachPoint first_reach(const std::vector<EpisodeRow>& episodes, double level);
// avg40_real of the last real episode, 0 if there is none.
double final_avg40(const std::vector<EpisodeRow>& episodes);
// Mean avg40_real over real episodes first..last (NaN when the run has none there).
double window_mean(const std::vector<EpisodeRow>& episodes, int first, int last);

const char* to_string(EpisodeKind k);
using train::to_string;

}  // namespace imb
