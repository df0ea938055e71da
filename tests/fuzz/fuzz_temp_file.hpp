#pragma once
// The host parsers under fuzzing read files (TOML scenarios, overrides, train
// configs, run folders): each input is written to one per-process scratch file
// first, and parsed on a small stack (on_small_stack).
#include <pthread.h>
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

// Runs fn() on a thread with a 256 KiB stack. A parser that recurses once per
// nesting level (toml++'s update_region_ends and table destructor did, issue
// 24: SIGSEGV at 20,000 levels on the 8 MiB main stack) then overflows at a
// few hundred levels, an input of a few kB that max_len and the dictionary's
// "a." and "[" reach, instead of 40 kB that mutations never grow to. fn must
// not throw.
template <class F>
void on_small_stack(F&& fn) {
  constexpr std::size_t kStackBytes = 256 * 1024;
  pthread_attr_t attr;
  pthread_t thread;
  if (pthread_attr_init(&attr) != 0 || pthread_attr_setstacksize(&attr, kStackBytes) != 0) std::abort();
  auto trampoline = [](void* arg) -> void* {
    (*static_cast<F*>(arg))();
    return nullptr;
  };
  if (pthread_create(&thread, &attr, trampoline, &fn) != 0 || pthread_join(thread, nullptr) != 0) std::abort();
  pthread_attr_destroy(&attr);
}

}  // namespace fuzz
