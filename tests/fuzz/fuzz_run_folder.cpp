// libFuzzer target: the run-folder readers of `imb report` and `imb sweep`
// (tools/experiments/run_folder.cpp): the whole input as a run's episodes.csv
// and as its summary.json, each read alone and as one folder, then the
// summaries the report derives from the episodes. Refusals are
// RunFolderErrors (std::exceptions); nothing else may happen.
#include <exception>
#include <filesystem>

#include "tests/fuzz/fuzz_temp_file.hpp"
#include "tools/experiments/run_folder.hpp"

namespace {

// This process's scratch run folder, created once.
const std::filesystem::path& run_dir() {
  static const std::filesystem::path dir = [] {
    std::filesystem::path d = fuzz::scratch_path("run", "");
    std::filesystem::create_directories(d);
    return d;
  }();
  return dir;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::filesystem::path& dir = run_dir();
  fuzz::write_scratch((dir / imb::train::kEpisodesCsv).string(), data, size);
  fuzz::write_scratch((dir / imb::train::kSummaryJson).string(), data, size);
  fuzz::on_small_stack([&] {  // deep nesting overflows at a few hundred bytes (fuzz_temp_file.hpp)
    try {
      const std::vector<imb::EpisodeRow> rows = imb::read_episodes_csv(dir / imb::train::kEpisodesCsv);
      for (const int level : imb::kReachLevels) (void)imb::first_reach(rows, level);
      (void)imb::final_avg40(rows);
      (void)imb::window_mean(rows, 1, 100);
    } catch (const std::exception&) {
    }
    try {
      (void)imb::read_summary_json(dir / imb::train::kSummaryJson);
    } catch (const std::exception&) {
    }
    try {
      (void)imb::read_run_folder(dir);
    } catch (const std::exception&) {
    }
  });
  return 0;
}
