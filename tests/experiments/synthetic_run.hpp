#pragma once
// Test-only: writes run folders in the format `imb train` writes, from a list
// of real-episode lengths, so the reader and the report can be checked on data
// whose answers the test knows. The last-40 averages are computed here, by the
// test, not by the code under test.
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "tools/experiments/run_folder.hpp"

namespace imb::test {

struct SyntheticRun {
  std::string variant = "imb";
  int seed = 1;
  std::vector<int> real_lengths;
  int sim_every = 0;  // > 0: a simulated episode after every sim_every-th real one
};

// Mean of the last ≤40 entries of lengths[0..k] (k 0-based), by brute force.
inline double last40_average(const std::vector<int>& lengths, std::size_t k) {
  const std::size_t first = k >= 39 ? k - 39 : 0;
  double sum = 0;
  for (std::size_t i = first; i <= k; ++i) sum += lengths[i];
  return sum / static_cast<double>(k - first + 1);
}

inline void write_text_file(const std::filesystem::path& file, const std::string& text) {
  std::filesystem::create_directories(file.parent_path());
  std::ofstream(file) << text;
}

inline std::string synthetic_episodes_csv(const SyntheticRun& run) {
  std::string csv = "episode,kind,real_index,steps,reward,avg40_real,sr,pt_mode,ve_loss,real_steps_total,wall_s\n";
  long long total = 0;
  int episode = 0;
  for (std::size_t k = 0; k < run.real_lengths.size(); ++k) {
    total += run.real_lengths[k];
    const double avg = last40_average(run.real_lengths, k);
    char row[256];
    std::snprintf(row, sizeof row, "%d,real,%zu,%d,%d,%.17g,0.25,off,,%lld,%.3f\n", ++episode, k + 1,
                  run.real_lengths[k], run.real_lengths[k], avg, total, 0.01 * static_cast<double>(k));
    csv += row;
    if (run.sim_every > 0 && (k + 1) % run.sim_every == 0) {
      // Simulated episodes add no real steps and must not move the real curves.
      std::snprintf(row, sizeof row, "%d,sim,%zu,1999,1999,%.17g,0.25,ve_training,0.0125,%lld,%.3f\n", ++episode,
                    k + 1, avg, total, 0.01 * static_cast<double>(k));
      csv += row;
    }
  }
  return csv;
}

inline std::string synthetic_summary_json(const SyntheticRun& run) {
  long long total = 0;
  for (int l : run.real_lengths) total += l;
  return "{\"variant\": \"" + run.variant + "\", \"seed\": " + std::to_string(run.seed) +
         ", \"episodes\": " + std::to_string(run.real_lengths.size()) +
         ", \"final_avg40\": 1.0, \"best_avg40\": 2.5, \"real_steps_total\": " + std::to_string(total) +
         ", \"sim_episodes\": 3, \"wall_s\": 12.5, \"steps_per_s\": 1000.0, \"config_file\": \"config.toml\", "
         "\"reach\": {\"500\": {\"episode\": 7, \"real_steps\": 1234}, \"1000\": {\"episode\": null, "
         "\"real_steps\": null}, \"1500\": {\"episode\": null, \"real_steps\": null}, \"1900\": {\"episode\": "
         "null, \"real_steps\": null}}}\n";
}

inline void write_synthetic_run(const std::filesystem::path& dir, const SyntheticRun& run) {
  write_text_file(dir / "episodes.csv", synthetic_episodes_csv(run));
  write_text_file(dir / "summary.json", synthetic_summary_json(run));
}

// Every file of a finished `imb train` run (train::kFinishedRunFiles): the
// synthetic episodes.csv and summary.json, a config.toml and gate.csv that no
// reader compares, and `blob` (a valid blob file) as final.imb and best.imb.
inline void write_finished_run(const std::filesystem::path& dir, const SyntheticRun& run,
                               const std::filesystem::path& blob) {
  write_synthetic_run(dir, run);
  write_text_file(dir / train::kConfigToml, "# synthetic\n");
  write_text_file(dir / train::kGateCsv, std::string(train::kGateHeader) + "\n");
  for (const char* name : {train::kFinalBlob, train::kBestBlob})
    std::filesystem::copy_file(blob, dir / name, std::filesystem::copy_options::overwrite_existing);
}

// lengths[i] = slope · (i + 1): a steady learner whose reach points have closed forms.
inline std::vector<int> ramp(int slope, int episodes) {
  std::vector<int> v;
  for (int i = 1; i <= episodes; ++i) v.push_back(slope * i);
  return v;
}

// Test directories are removed when the test process exits, unless
// IMB_KEEP_TEST_DIRS is set (to look at what a failing test wrote).
struct TempDirs {
  std::vector<std::filesystem::path> dirs;
  ~TempDirs() {
    if (std::getenv("IMB_KEEP_TEST_DIRS")) return;
    std::error_code ec;
    for (const auto& d : dirs) std::filesystem::remove_all(d, ec);
  }
};

// A fresh, empty directory under the system temp dir, unique per test and process.
inline std::filesystem::path fresh_dir(const std::string& name) {
  static TempDirs created;
  const auto dir = std::filesystem::temp_directory_path() /
                   ("imb_report_test_" + name + "_" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  created.dirs.push_back(dir);
  return dir;
}

// Writes each run into root/<variant>-s<seed> and reads it back with the
// harness's reader.
inline std::vector<RunFolder> write_and_read_runs(const std::filesystem::path& root,
                                                  const std::vector<SyntheticRun>& runs) {
  std::vector<RunFolder> out;
  for (const SyntheticRun& r : runs) {
    const std::filesystem::path dir = root / (r.variant + "-s" + std::to_string(r.seed));
    write_synthetic_run(dir, r);
    out.push_back(read_run_folder(dir));
  }
  return out;
}

}  // namespace imb::test
