#pragma once
// The host parsers under fuzzing read files (TOML scenarios, overrides, train
// configs, run folders): each input is written to one per-process scratch file
// first, and parsed on a small stack (on_small_stack).
#include <sys/resource.h>
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

extern "C" void* __libc_stack_end;  // glibc: the top of the main thread's stack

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

// Runs fn() with at most 128 KiB of stack below this call: the main
// thread's stack limit (RLIMIT_STACK, which Linux checks whenever the stack
// grows) is lowered to what it uses now plus that, once. A parser that
// recurses once per nesting level then overflows at a depth a few hundred
// bytes of input reach, which the dictionary's "a.a.a…"/"{a={a=…" and
// libFuzzer's stack-depth feature (it keeps inputs that recurse deeper) get
// to; the 40 kB that overflowed 8 MiB in issue 24 (train_config's read_table,
// toml++'s update_region_ends and table destructor) they never would. With
// the old reader, fuzz_train_config found such an overflow from the seeds in
// ~5,000 runs. Valid inputs (at most 32 levels, toml_file.hpp) need under
// 90 KiB: 32 nested inline tables, the deepest frames, pass; 48 overflow.
// (A thread with a small stack would hide the depth from that feature.)
template <class F>
void on_small_stack(F&& fn) {
  static const bool limited = [] {
    constexpr std::uintptr_t kStackBytes = 128 * 1024, kArgsAndEnvironment = 64 * 1024;
    char here = 0;
    const auto top = reinterpret_cast<std::uintptr_t>(__libc_stack_end);
    rlimit r{};
    if (getrlimit(RLIMIT_STACK, &r) != 0) std::abort();
    r.rlim_cur = (top - reinterpret_cast<std::uintptr_t>(&here)) + kArgsAndEnvironment + kStackBytes;
    return setrlimit(RLIMIT_STACK, &r) == 0;
  }();
  if (!limited) std::abort();
  fn();
}

}  // namespace fuzz
