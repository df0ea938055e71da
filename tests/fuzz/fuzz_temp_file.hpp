#pragma once
// The host parsers under fuzzing read files (TOML scenarios, overrides, train
// configs): each input is written to one per-process scratch file first.
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

namespace fuzz {

// Path of this process's scratch file, `<TMPDIR>/imbrt-fuzz-<name>-<pid><suffix>`.
inline const std::string& scratch_path(const char* name, const char* suffix) {
  static const std::string path = [&] {
    const char* dir = std::getenv("TMPDIR");
    return std::string(dir != nullptr && *dir != '\0' ? dir : "/tmp") + "/imbrt-fuzz-" + name + "-" +
           std::to_string(::getpid()) + suffix;
  }();
  return path;
}

// Replaces the scratch file's contents; aborts if that is impossible, since a
// stale file would make every later input test the same bytes.
inline void write_scratch(const std::string& path, const std::uint8_t* data, std::size_t size) {
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (f == nullptr) std::abort();
  const bool ok = std::fwrite(data, 1, size, f) == size;
  if (std::fclose(f) != 0 || !ok) std::abort();
}

}  // namespace fuzz
