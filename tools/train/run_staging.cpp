#include "tools/train/run_staging.hpp"

#include <unistd.h>

#include <string>
#include <vector>

#include "tools/train/run_folder_format.hpp"

namespace imb::train {
namespace fs = std::filesystem;

RunStaging::RunStaging(const fs::path& run_dir)
    : lock_(run_dir), dir_(run_dir), staging_(run_dir / (kStagingPrefix + std::to_string(::getpid()))) {
  std::vector<fs::path> stale;
  for (const auto& entry : fs::directory_iterator(dir_))
    if (entry.path().filename().string().rfind(kStagingPrefix, 0) == 0) stale.push_back(entry.path());
  for (const fs::path& p : stale) fs::remove_all(p);
  fs::create_directory(staging_);
}

RunStaging::~RunStaging() {
  if (committed_) return;
  std::error_code ec;
  fs::remove_all(staging_, ec);
}

void RunStaging::commit() {
  for (auto it = kRunFiles.rbegin(); it != kRunFiles.rend(); ++it) fs::remove(dir_ / *it);
  for (const char* name : kRunFiles)
    if (fs::exists(staging_ / name)) fs::rename(staging_ / name, dir_ / name);
  fs::remove_all(staging_);
  committed_ = true;
}

}  // namespace imb::train
