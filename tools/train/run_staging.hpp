#pragma once
// A run folder never mixes files of two runs (docs/trainer.md, "Run folder"):
// a run holds the folder's lock, writes its files in DIR/.staging-<pid>/, and
// only when it has finished replaces the previous run's files with them. A run
// that fails or is killed leaves the previous run as it was.
#include <filesystem>

#include "tools/common/folder_lock.hpp"

namespace imb::train {

class RunStaging {
 public:
  // Locks `run_dir` (FolderBusy when another command holds it), removes what
  // killed runs left in it (.staging-*: nobody else can be using them now)
  // and creates a fresh staging folder.
  explicit RunStaging(const std::filesystem::path& run_dir);
  // Without commit(): removes the staging folder.
  ~RunStaging();
  RunStaging(const RunStaging&) = delete;
  RunStaging& operator=(const RunStaging&) = delete;

  // Where this run writes its files.
  const std::filesystem::path& path() const { return staging_; }
  // Removes every file of the previous run (kRunFiles, summary.json first),
  // then moves this run's in (summary.json last): at no moment does the
  // folder hold files of both. Other files in the folder are left alone.
  void commit();

 private:
  FolderLock lock_;
  std::filesystem::path dir_, staging_;
  bool committed_ = false;
};

}  // namespace imb::train
