#pragma once
// The files this process has read (docs/cli.md, "Output policy": no output
// replaces an input). The input policy records every file it opens
// (input_file.hpp, from the opened descriptor's fstat); the output policy asks
// before it writes a target (atomic_file.hpp, check_output_target). A file is
// its st_dev and st_ino, so a hard or symbolic link to an input counts too.
// Header-only, like input_file.hpp, so every reader records without a link
// dependency.
#include <sys/stat.h>
#include <sys/types.h>

#include <mutex>
#include <optional>
#include <string>
#include <vector>

namespace imb::inputs {

struct InputFile {
  dev_t device;
  ino_t inode;
  std::string path;  // as the command named it
};

inline std::mutex registry_lock;
inline std::vector<InputFile> registry;

inline void record(dev_t device, ino_t inode, const std::string& path) {
  const std::lock_guard<std::mutex> guard(registry_lock);
  for (const InputFile& in : registry)
    if (in.device == device && in.inode == inode) return;
  registry.push_back({device, inode, path});
}

// The path an input with this identity was read as, if one was and it is
// still that file: an input deleted since frees its inode number, which a new
// file may then get (a long-lived process, e.g. a test binary, sees this).
inline std::optional<std::string> find(dev_t device, ino_t inode) {
  const std::lock_guard<std::mutex> guard(registry_lock);
  for (const InputFile& in : registry) {
    if (in.device != device || in.inode != inode) continue;
    struct stat now {};
    if (::stat(in.path.c_str(), &now) == 0 && now.st_dev == device && now.st_ino == inode) return in.path;
  }
  return std::nullopt;
}

}  // namespace imb::inputs
