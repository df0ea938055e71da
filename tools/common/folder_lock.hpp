#pragma once
// One `imb` command at a time per output folder (docs/cli.md, "Output folders").
// Every command that writes a folder (train, sweep, report, campaign, hil)
// holds its FolderLock for the command's life: a second command on the same
// folder fails at once, naming the folder and the holder, instead of
// interleaving its files with the first one's.
//
// The lock is an open-file-description lock (fcntl F_OFD_SETLK) on DIR/.lock,
// holding the owner's pid: the kernel drops it when the owner dies, however it
// dies, so a killed command never leaves the folder locked, and a reader can
// test it (holder()) without taking it. It is not inherited by exec'd children.
#include <sys/types.h>

#include <filesystem>
#include <optional>
#include <stdexcept>
#include <vector>

namespace imb {

inline constexpr const char kFolderLockFile[] = ".lock";

// "DIR is in use by another imb (pid N)": the folder is locked by another command.
class FolderBusy : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class FolderLock {
 public:
  // Creates `dir` when missing and locks it; throws FolderBusy when another
  // command holds it, std::runtime_error naming the folder when the lock file
  // cannot be made.
  explicit FolderLock(const std::filesystem::path& dir);
  // Removes DIR/.lock, then the folders this lock created if they are still
  // empty (a refused command leaves no empty output folder). An interrupted
  // command's signal handler removes DIR/.lock too (cleanup_on_signal.hpp).
  ~FolderLock();
  FolderLock(const FolderLock&) = delete;
  FolderLock& operator=(const FolderLock&) = delete;

  const std::filesystem::path& dir() const { return dir_; }

  // The pid of the command holding `dir`'s lock, or nullopt when none does;
  // 0 when it is held but its pid is not readable. Never takes the lock.
  static std::optional<pid_t> holder(const std::filesystem::path& dir);

 private:
  std::filesystem::path dir_;
  int fd_ = -1;
  std::vector<std::filesystem::path> created_dirs_;  // by this lock, deepest first
  int cleanup_slot_ = -1;                             // DIR/.lock in the signal handler's table
};

}  // namespace imb
