#include "tools/common/folder_lock.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstdlib>
#include <cstring>
#include <string>
#include <thread>

#include "tools/common/atomic_file.hpp"
#include "tools/common/cleanup_on_signal.hpp"

namespace imb {
namespace fs = std::filesystem;

namespace {

struct flock whole_file(short type) {
  struct flock l {};
  l.l_type = type;
  l.l_whence = SEEK_SET;
  l.l_start = 0;
  l.l_len = 0;  // to the end, however long
  l.l_pid = 0;  // required 0 for OFD locks
  return l;
}

std::optional<pid_t> pid_written_in(int fd) {
  char buf[32] = {};
  const ssize_t n = pread(fd, buf, sizeof buf - 1, 0);
  if (n <= 0) return std::nullopt;
  char* end = nullptr;
  const long pid = std::strtol(buf, &end, 10);
  if (end == buf || (*end != '\n' && *end != '\0') || pid <= 0) return std::nullopt;
  return static_cast<pid_t>(pid);
}

// The holder writes its pid just after it takes the lock: give it a moment.
pid_t holder_pid(int fd) {
  for (int i = 0; i < 50; ++i) {
    if (const auto pid = pid_written_in(fd)) return *pid;
    std::this_thread::sleep_for(std::chrono::milliseconds(4));
  }
  return 0;
}

std::string pid_text(pid_t pid) { return pid > 0 ? "pid " + std::to_string(pid) : "pid unknown"; }

bool same_file(int fd, const fs::path& file) {
  struct stat ours {}, there {};
  return fstat(fd, &ours) == 0 && stat(file.c_str(), &there) == 0 && ours.st_dev == there.st_dev &&
         ours.st_ino == there.st_ino;
}

}  // namespace

FolderLock::FolderLock(const fs::path& dir) : dir_(dir) {
  created_dirs_ = create_output_folders(dir);
  const fs::path file = dir / kFolderLockFile;
  // A previous holder removes the file as it lets go: retry until the file we
  // locked is the one at the path, so two commands never lock two inodes.
  for (int attempt = 0; fd_ < 0; ++attempt) {
    const int fd = ::open(file.c_str(), O_RDWR | O_CREAT | O_CLOEXEC | O_NOFOLLOW, 0644);
    if (fd < 0) {
      const int err = errno;
      remove_folders_if_empty(created_dirs_);
      throw std::runtime_error("cannot lock " + dir.string() + ": " + file.string() + ": " + std::strerror(err));
    }
    struct flock l = whole_file(F_WRLCK);
    if (fcntl(fd, F_OFD_SETLK, &l) != 0) {
      const int err = errno;
      const bool busy = err == EAGAIN || err == EACCES;
      const pid_t pid = busy ? holder_pid(fd) : 0;
      ::close(fd);
      remove_folders_if_empty(created_dirs_);
      if (busy) throw FolderBusy(dir.string() + " is in use by another imb (" + pid_text(pid) + ")");
      throw std::runtime_error("cannot lock " + dir.string() + ": " + file.string() + ": " + std::strerror(err));
    }
    if (same_file(fd, file)) {
      fd_ = fd;
    } else {
      ::close(fd);
      if (attempt >= 100) throw std::runtime_error("cannot lock " + dir.string() + ": " + file.string() + " keeps changing");
    }
  }
  const std::string pid = std::to_string(::getpid()) + "\n";
  if (ftruncate(fd_, 0) != 0 || pwrite(fd_, pid.data(), pid.size(), 0) != static_cast<ssize_t>(pid.size())) {
    const int err = errno;
    ::unlink(file.c_str());
    ::close(fd_);
    remove_folders_if_empty(created_dirs_);
    throw std::runtime_error("cannot write " + file.string() + ": " + std::strerror(err));
  }
  cleanup_slot_ = cleanup::track_temporary(file);  // an interrupted command leaves no .lock either
}

FolderLock::~FolderLock() {
  ::unlink((dir_ / kFolderLockFile).c_str());  // still held: nobody else has it yet
  cleanup::untrack_temporary(cleanup_slot_);
  ::close(fd_);
  remove_folders_if_empty(created_dirs_);  // a refused command leaves no empty output folder
}

std::optional<pid_t> FolderLock::holder(const fs::path& dir) {
  const int fd = ::open((dir / kFolderLockFile).c_str(), O_RDONLY | O_CLOEXEC | O_NOFOLLOW);
  if (fd < 0) return std::nullopt;
  struct flock l = whole_file(F_RDLCK);  // what would conflict with a reader: any holder
  std::optional<pid_t> pid;
  if (fcntl(fd, F_OFD_GETLK, &l) == 0 && l.l_type != F_UNLCK) pid = holder_pid(fd);
  ::close(fd);
  return pid;
}

}  // namespace imb
