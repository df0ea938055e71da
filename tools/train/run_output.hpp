#pragma once
// Writes the run folder of `imb train` (names fixed by docs/architecture.md
// and read by tools/experiments/run_folder.hpp; file names, headers, summary.json
// keys and PtMode in run_folder_format.hpp):
//   config.toml   resolved configuration
//   episodes.csv  one row per episode (header kEpisodesHeader)
//   gate.csv      per real episode: deployment gate, VE held-out error, model share, updates
//   final.imb, best.imb, summary.json (written last: its presence marks a finished run)
#include <cstdio>
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "tools/train/run_folder_format.hpp"
#include "tools/train/trainer.hpp"

namespace imb::train {

std::string episode_csv_row(const EpisodeRecord& r);

std::string gate_csv_row(const EpisodeRecord& r, bool with_validation = false);

struct FinalEval {
  BlobEval best, final;
  std::string deployed;  // file name of the blob that passed ("" = none)
};

class EpisodeCsv {
 public:
  EpisodeCsv(const std::filesystem::path& file, const char* header);
  ~EpisodeCsv();
  EpisodeCsv(const EpisodeCsv&) = delete;
  EpisodeCsv& operator=(const EpisodeCsv&) = delete;
  void write(const EpisodeRecord& r);
  void write_row(const std::string& row);

 private:
  std::string file_;
  std::FILE* f_ = nullptr;
};

// The first real episode at which avg40_real reached each of kReachLevels.
std::map<int, ReachPoint> reach_points(const std::vector<EpisodeRecord>& rows);

// calibration: summary.json "ve_calibration" (null without a held-out split).
// cpu_s: CPU seconds of the process so far (the sweep's budget is CPU, not wall).
std::string summary_json(const Trainer& t, const std::vector<EpisodeRecord>& rows,
                         double wall_s, double cpu_s, const std::string& config_file, const std::string& commit,
                         const FinalEval& eval, const std::optional<VeCalibration>& calibration = std::nullopt);

}  // namespace imb::train
