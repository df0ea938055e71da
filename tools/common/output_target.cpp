// The output policy's checks of a target (what may be replaced) and of
// standard output (atomic_file.hpp).
#include <sys/stat.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <iostream>
#include <mutex>
#include <stdexcept>
#include <vector>

#include "tools/common/atomic_file.hpp"

namespace imb {

namespace fs = std::filesystem;

namespace {

struct InputFile {
  dev_t device;
  ino_t inode;
  std::string path;
};

std::mutex g_inputs_lock;
std::vector<InputFile> g_inputs;

// Why `st` may not be replaced by a regular file; nullptr if it may.
const char* refusal(const struct stat& st) {
  if (S_ISREG(st.st_mode)) return nullptr;
  if (S_ISDIR(st.st_mode)) return "is a directory";
  if (S_ISLNK(st.st_mode))
    return "is a symbolic link (outputs are never written through or over a link: name the file it points to)";
  if (S_ISCHR(st.st_mode) || S_ISBLK(st.st_mode)) return "is a device node, not a regular file";
  if (S_ISFIFO(st.st_mode)) return "is a FIFO, not a regular file";
  if (S_ISSOCK(st.st_mode)) return "is a socket, not a regular file";
  return "is not a regular file";
}

}  // namespace

void note_input(const fs::path& file) {
  struct stat st {};
  if (::stat(file.c_str(), &st) != 0) return;  // the reader reports it
  const std::lock_guard<std::mutex> guard(g_inputs_lock);
  for (const InputFile& in : g_inputs)
    if (in.device == st.st_dev && in.inode == st.st_ino) return;
  g_inputs.push_back({st.st_dev, st.st_ino, file.string()});
}

void check_output_target(const fs::path& target) {
  struct stat st {};
  if (::lstat(target.c_str(), &st) != 0) return;  // nothing there yet (or the write reports why)
  if (const char* why = refusal(st)) throw std::runtime_error("cannot write " + target.string() + ": " + why);
  const std::lock_guard<std::mutex> guard(g_inputs_lock);
  for (const InputFile& in : g_inputs) {
    if (in.device != st.st_dev || in.inode != st.st_ino) continue;
    const bool same_name = fs::path(in.path).lexically_normal() == target.lexically_normal();
    throw std::runtime_error("cannot write " + target.string() + ": it is " +
                             (same_name ? std::string("an input") : "the same file as the input " + in.path) +
                             " of this command (refusing to replace it)");
  }
}

std::optional<std::string> close_standard_output() {
  // A write that failed on the way (more than stdio's buffer) left its
  // reason in errno, unless a later call failed too: the best reason known.
  const int earlier_error = std::ferror(stdout) != 0 || std::cout.bad() ? errno : 0;
  // std::cout writes through stdout (synced with stdio), so its flush is the
  // first to meet an error in the buffer: errno is taken right there.
  errno = 0;
  std::cout.flush();
  int error = std::cout.bad() ? errno : 0;
  errno = 0;
  const bool flushed = std::fflush(stdout) == 0;
  if (!flushed && error == 0) error = errno;
  if (error == 0) error = earlier_error;
  const bool failed = std::cout.bad() || !flushed || std::ferror(stdout) != 0;
  if (!failed) {
    errno = 0;
    // The last deferred write error (NFS) shows only at close; a standard
    // output that was never open (`>&-`) and never written is no failure.
    if (std::fclose(stdout) == 0 || errno == EBADF) return std::nullopt;
    error = errno;
  }
  return "cannot write standard output: " + std::string(error != 0 ? std::strerror(error) : "a write failed");
}

}  // namespace imb
