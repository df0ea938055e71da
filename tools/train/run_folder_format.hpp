#pragma once
// The run folder's vocabulary, owned here once: `imb train` writes it
// (tools/train/run_output.hpp) and the experiment harness reads it
// (tools/experiments/run_folder.hpp).
#include <array>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json_fwd.hpp>

namespace imb::train {

// The run folder's files (docs/architecture.md). `imb train` writes them in
// DIR/.staging-<pid>/ and moves them into DIR only once the run has finished
// (train_run.cpp), summary.json last, so its presence marks a finished run.
inline constexpr const char kConfigToml[] = "config.toml";
inline constexpr const char kEpisodesCsv[] = "episodes.csv";
inline constexpr const char kGateCsv[] = "gate.csv";
inline constexpr const char kFinalBlob[] = "final.imb";
inline constexpr const char kBestBlob[] = "best.imb";
inline constexpr const char kDeployedBlob[] = "deployed.imb";  // a copy of the one that passed, if any
inline constexpr const char kSummaryJson[] = "summary.json";
// The checkpoint tests (eval.every > 0), one row per checkpoint; absent without them.
inline constexpr const char kCheckpointsCsv[] = "checkpoints.csv";

// The files every finished run has; deployed.imb is the one file that may be absent.
inline constexpr std::array<const char*, 6> kFinishedRunFiles{kConfigToml, kEpisodesCsv, kGateCsv,
                                                              kFinalBlob,  kBestBlob,   kSummaryJson};
// Every file of a run, summary.json last: what a re-run into the folder replaces.
inline constexpr std::array<const char*, 8> kRunFiles{kConfigToml, kEpisodesCsv,  kGateCsv,       kFinalBlob,
                                                      kBestBlob,   kDeployedBlob, kCheckpointsCsv, kSummaryJson};
// Where a run in progress writes them, inside its run folder (".staging-<pid>").
inline constexpr const char kStagingPrefix[] = ".staging-";

// The first of kFinishedRunFiles that `dir` lacks as a regular file, or
// nullopt when it has them all. Whether they parse is for their readers
// (tools/experiments/run_folder.hpp, finished_run_problem).
std::optional<std::string> missing_run_file(const std::filesystem::path& dir);

// The header episodes.csv starts with, exactly.
inline constexpr const char* kEpisodesHeader =
    "episode,kind,real_index,steps,reward,avg40_real,sr,pt_mode,ve_loss,real_steps_total,wall_s";

// checkpoints.csv: after real episode real_index, best() (what best.imb would
// be) and the learner (final.imb), each exported and run `episodes`
// noise-free episodes as the end-of-run test runs them (same plant seed).
inline constexpr const char* kCheckpointsHeader =
    "real_index,real_steps_total,episodes,best_survived,best_mean_return,learner_survived,learner_mean_return";

inline constexpr const char* kGateHeader =
    "real_index,deployed_generation,gate_learner,gate_deployed,deployed_learner,restored_best,"
    "ve_heldout,model_share,updates";
// Appended to kGateHeader when the run holds out a validation split (ensemble
// variants with ve.validation_share > 0): the members' mean loss (7) on it, and
// each member's, separated by ';'. Without a split the file is as before.
inline constexpr const char* kGateValidationColumns = ",ve_val_error,ve_val_error_members";

// summary.json's top-level keys that the harness reads back; the rest are
// the trainer's own record, spelled only where it writes them.
namespace summary_key {
inline constexpr const char kVariant[] = "variant";
inline constexpr const char kSeed[] = "seed";
inline constexpr const char kEpisodes[] = "episodes";
inline constexpr const char kFinalAvg40[] = "final_avg40";
inline constexpr const char kBestAvg40[] = "best_avg40";
inline constexpr const char kRealStepsTotal[] = "real_steps_total";
inline constexpr const char kSimEpisodes[] = "sim_episodes";
inline constexpr const char kUpdates[] = "updates";
inline constexpr const char kWallS[] = "wall_s";
inline constexpr const char kCpuS[] = "cpu_s";    // CPU seconds of the whole `imb train` process
inline constexpr const char kStepsPerS[] = "steps_per_s";
inline constexpr const char kConfigFile[] = "config_file";
inline constexpr const char kCommit[] = "commit";
inline constexpr const char kReach[] = "reach";            // level (as text) → ReachPoint
inline constexpr const char kFinalEval[] = "final_eval";   // blob file → BlobEval, plus kDeployed
inline constexpr const char kDeployed[] = "deployed";      // file name of the deployed blob, or null
}  // namespace summary_key

// The last-40 averages summary.json "reach" records and the report tracks
// (the paper's Fig. 8 levels, and 1900 ≈ solved).
inline constexpr std::array<int, 4> kReachLevels{500, 1000, 1500, 1900};

// When a run's last-40 average of real episodes first reached a level; both
// empty if it never did (null in summary.json).
struct ReachPoint {
  std::optional<int> episode;             // real-episode index (real_index)
  std::optional<std::int64_t> real_steps; // real environment steps by then
};

// summary.json "final_eval": the end-of-run test of one exported blob,
// noise-free episodes on the plant.
struct BlobEval {
  std::string file;  // the key it is stored under, not part of the object
  int episodes = 0, balanced = 0;  // balanced: episodes that survived (the plant's definition)
  double mean_steps = 0, worst_abs_theta = 0, rms_theta = 0, worst_abs_x = 0;
  double mean_return = 0;  // the plant's reward summed, mean over the episodes (older runs: 0)
  bool passed = false;
  std::vector<float> ve_bound;  // the blob's calibrated VE bound (empty: none)
};

// The one spelling of both objects, for nlohmann's `j = value` / `j.get<T>()`:
// the trainer writes ordered JSON (its key order is the file's), the harness
// reads plain JSON. from_json throws nlohmann::json::exception for a missing
// key or a wrong type; keys older runs lack (BlobEval mean_steps, passed,
// ve_bound) keep their defaults.
void to_json(nlohmann::ordered_json& j, const ReachPoint& p);
void from_json(const nlohmann::json& j, ReachPoint& p);
void to_json(nlohmann::ordered_json& j, const BlobEval& e);
void from_json(const nlohmann::json& j, BlobEval& e);

// nlohmann writes a NaN as null; this reads it back as NaN rather than refuse the run.
double number_or_nan(const nlohmann::json& j);

// The performance threshold's state (episodes.csv column pt_mode).
enum class PtMode { off, armed, ve_training };

inline const char* to_string(PtMode m) {
  switch (m) {
    case PtMode::off: return "off";
    case PtMode::armed: return "armed";
    case PtMode::ve_training: return "ve_training";
  }
  return "?";
}

// The inverse of to_string; empty for any other text.
inline std::optional<PtMode> pt_mode_from_string(std::string_view text) {
  for (const PtMode m : {PtMode::off, PtMode::armed, PtMode::ve_training})
    if (text == to_string(m)) return m;
  return std::nullopt;
}

}  // namespace imb::train
