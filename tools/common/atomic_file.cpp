#include "tools/common/atomic_file.hpp"

#include <fcntl.h>
#include <signal.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <mutex>
#include <set>
#include <stdexcept>
#include <system_error>

#include "tools/common/cleanup_on_signal.hpp"

namespace imb {

namespace fs = std::filesystem;

namespace {

constexpr std::string_view kTemporaryMark = ".tmp-";

[[noreturn]] void cannot_write(const fs::path& target, const std::string& reason) {
  throw std::runtime_error("cannot write " + target.string() + ": " + reason);
}

bool write_all(int fd, std::string_view content) {
  while (!content.empty()) {
    const ssize_t n = ::write(fd, content.data(), content.size());
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return false;
    content.remove_prefix(static_cast<std::size_t>(n));
  }
  return true;
}

// Writes `content` to `temp`; errors name `target`, the file the user asked
// for. Whatever is at `temp` carries our pid, so it is ours to replace; the
// new file is created exclusively and never through a link planted there.
void write_whole(const fs::path& temp, std::string_view content, const fs::path& target, FileAccess access) {
  ::unlink(temp.c_str());
  const mode_t mode = access == FileAccess::owner_only ? 0600 : 0666;
  const int fd = ::open(temp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, mode);
  if (fd < 0) cannot_write(target, std::strerror(errno));
  const bool wrote = write_all(fd, content) && ::fsync(fd) == 0;
  const int write_errno = errno;
  const bool closed = ::close(fd) == 0;  // a full disk or NFS may only show here
  if (!wrote || !closed) cannot_write(target, std::strerror(wrote ? errno : write_errno));
}

void fsync_path(const fs::path& path, int flags, const fs::path& target) {
  const int fd = ::open(path.empty() ? "." : path.c_str(), flags | O_CLOEXEC);
  if (fd < 0) cannot_write(target, std::strerror(errno));
  const bool synced = ::fsync(fd) == 0;
  const int sync_errno = errno;
  ::close(fd);
  if (!synced) cannot_write(target, std::strerror(sync_errno));
}

// The pid of a temporary's name (".name.tmp-PID"), 0 if it is not one.
pid_t temporary_owner(const std::string& name) {
  const std::size_t mark = name.rfind(kTemporaryMark);
  if (name.empty() || name[0] != '.' || mark == std::string::npos) return 0;
  const std::string digits = name.substr(mark + kTemporaryMark.size());
  const auto is_digit = [](char c) { return c >= '0' && c <= '9'; };
  if (digits.empty() || digits.size() > 9 || !std::all_of(digits.begin(), digits.end(), is_digit)) return 0;
  return static_cast<pid_t>(std::stol(digits));
}

// Removes the temporaries a killed process (SIGKILL, power loss) left in
// `dir`: our user's regular files whose pid no longer runs on this machine.
// Once per folder and process; a folder that cannot be listed is left alone
// (the write then reports the real problem).
void remove_stale_temporaries(const fs::path& dir) {
  static std::mutex lock;
  static std::set<fs::path> swept;
  std::error_code ec;
  const fs::path folder = fs::absolute(dir.empty() ? fs::path(".") : dir, ec).lexically_normal();
  if (ec) return;
  {
    const std::lock_guard<std::mutex> guard(lock);
    if (!swept.insert(folder).second) return;
  }
  for (fs::directory_iterator it(folder, ec), end; !ec && it != end; it.increment(ec)) {
    const pid_t owner = temporary_owner(it->path().filename().string());
    if (owner <= 0 || owner == ::getpid()) continue;
    if (::kill(owner, 0) == 0 || errno != ESRCH) continue;  // running (EPERM: someone else's)
    struct stat st {};
    if (::lstat(it->path().c_str(), &st) == 0 && S_ISREG(st.st_mode) && st.st_uid == ::geteuid())
      ::unlink(it->path().c_str());
  }
}

}  // namespace

// Creates the missing levels of `dir`; returns them, deepest first.
std::vector<fs::path> create_output_folders(const fs::path& dir) {
  std::vector<fs::path> missing;
  std::error_code ec;
  for (fs::path p = dir; !p.empty() && !fs::exists(fs::symlink_status(p, ec)); p = p.parent_path()) {
    missing.push_back(p);
    if (p == p.parent_path()) break;
  }
  fs::create_directories(dir, ec);
  if (ec) {
    for (const fs::path& p : missing) fs::remove(p, ec);
    throw std::runtime_error("cannot create output folder " + dir.string() + ": " + ec.message());
  }
  return missing;
}

// rmdir, not remove_all: a folder someone else filled meanwhile stays.
void remove_folders_if_empty(const std::vector<fs::path>& folders) {
  for (const fs::path& f : folders) ::rmdir(f.c_str());
}

fs::path StagedFiles::temporary_name(const fs::path& file) {
  return file.parent_path() /
         ("." + file.filename().string() + std::string(kTemporaryMark) + std::to_string(::getpid()));
}

StagedFiles::~StagedFiles() {
  for (const Staged& s : staged_) {
    ::unlink(temporary_name(s.target).c_str());
    cleanup::untrack_temporary(s.cleanup_slot);
  }
  if (!committed_) remove_folders_if_empty(created_folders_);
}

fs::path StagedFiles::stage(const fs::path& file, bool adopted) {
  const fs::path target = dir_ / file;
  check_output_target(target);  // before any work on it
  if (!dir_.empty()) {
    const std::vector<fs::path> created = create_output_folders(dir_);
    created_folders_.insert(created_folders_.end(), created.begin(), created.end());
  }
  remove_stale_temporaries(target.parent_path());
  // Tracked before it exists, so a signal or failure from here on removes it.
  staged_.push_back({target, cleanup::track_temporary(temporary_name(target)), adopted});
  return temporary_name(target);
}

void StagedFiles::write(const fs::path& file, std::string_view content, FileAccess access) {
  const fs::path temp = stage(file, false);
  write_whole(temp, content, staged_.back().target, access);
}

void StagedFiles::adopt(const fs::path& file) {
  const fs::path temp = stage(file, true);
  ::unlink(temp.c_str());  // only what the program writes from now on is taken
}

void StagedFiles::commit() {
  // Everything that can be foreseen is refused before the first rename rather than half-way.
  for (const Staged& s : staged_) {
    const fs::path temp = temporary_name(s.target);
    struct stat st {};
    if (::lstat(temp.c_str(), &st) != 0 || !S_ISREG(st.st_mode))
      throw std::runtime_error("output missing: " + temp.string());
    check_output_target(s.target);
    if (s.adopted) fsync_path(temp, O_RDONLY, s.target);
  }
  std::set<fs::path> folders;
  while (!staged_.empty()) {
    const Staged& s = staged_.front();
    if (std::rename(temporary_name(s.target).c_str(), s.target.c_str()) != 0)
      cannot_write(s.target, std::strerror(errno));
    cleanup::untrack_temporary(s.cleanup_slot);
    folders.insert(s.target.parent_path());
    staged_.erase(staged_.begin());  // in place: nothing left to clean up
  }
  committed_ = true;
  for (const fs::path& f : folders) fsync_path(f, O_RDONLY | O_DIRECTORY, f);  // the renames survive a crash
}

void write_file_atomically(const fs::path& file, std::string_view content, FileAccess access) {
  StagedFiles staged;
  staged.write(file, content, access);
  staged.commit();
}

void check_folder_writable(const fs::path& dir) {
  const std::vector<fs::path> created = create_output_folders(dir);
  const fs::path probe = dir / ".write-probe";
  try {
    write_file_atomically(probe, "probe\n");
  } catch (...) {
    remove_folders_if_empty(created);
    throw;
  }
  std::error_code ec;
  fs::remove(probe, ec);
  remove_folders_if_empty(created);
  if (ec) throw std::runtime_error("cannot remove the probe file in " + dir.string() + ": " + ec.message());
}

}  // namespace imb
