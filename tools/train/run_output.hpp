#pragma once
// Writes the run folder of `imb train` (names fixed by docs/architecture.md
// and read by the report helper's run_folder.hpp):
//   config.toml   resolved configuration
//   episodes.csv  one row per episode (header kEpisodesHeader)
//   final.imb, best.imb, summary.json
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "tools/train/trainer.hpp"

namespace imb::train {

inline constexpr const char* kEpisodesHeader =
    "episode,kind,real_index,steps,reward,avg40_real,sr,pt_mode,ve_loss,real_steps_total,wall_s";

std::string episode_csv_row(const EpisodeRecord& r);

class EpisodeCsv {
 public:
  explicit EpisodeCsv(const std::filesystem::path& file);
  ~EpisodeCsv();
  EpisodeCsv(const EpisodeCsv&) = delete;
  EpisodeCsv& operator=(const EpisodeCsv&) = delete;
  void write(const EpisodeRecord& r);

 private:
  std::FILE* f_ = nullptr;
};

struct ReachLevel {
  int level;
  int episode = -1;  // real_index, -1 = never
  std::int64_t real_steps = -1;
};

// Tracks the first real episode at which avg40_real reached each level.
std::vector<ReachLevel> reach_levels(const std::vector<EpisodeRecord>& rows);

std::string summary_json(const Trainer& t, const std::vector<EpisodeRecord>& rows,
                         double wall_s, const std::string& config_file, const std::string& commit);

void write_text(const std::filesystem::path& file, const std::string& text);

}  // namespace imb::train
