#include "tools/common/cleanup_on_signal.hpp"

#include <sched.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <csignal>
#include <cstdlib>
#include <cstring>
#include <mutex>

namespace imb::cleanup {
namespace {

constexpr int kHandledSignals[] = {SIGINT, SIGTERM, SIGHUP, SIGPIPE};

// Fixed tables the handler can walk without allocating: a temporary's path
// is a malloc'd string owned by its slot (nullptr: free slot).
constexpr std::size_t kTemporarySlots = 4096;
constexpr std::size_t kChildSlots = 64;
std::atomic<char*> g_temporaries[kTemporarySlots];
std::atomic<pid_t> g_children[kChildSlots];
// Handlers running now; a path is freed only while none is, so a handler on
// another thread never reads a freed string.
std::atomic<int> g_handlers_running{0};

void on_signal(int sig) {
  remove_everything_tracked();
  std::signal(sig, SIG_DFL);
  std::raise(sig);  // blocked until the handler returns, then ends imb as the signal would have
}

void install_handler_once() {
  static std::once_flag once;
  std::call_once(once, [] {
    for (const int sig : kHandledSignals) {
      struct sigaction current {};
      if (sigaction(sig, nullptr, &current) != 0) continue;
      if ((current.sa_flags & SA_SIGINFO) != 0 || current.sa_handler != SIG_DFL) continue;  // the caller's choice
      struct sigaction handler {};
      handler.sa_handler = on_signal;
      sigfillset(&handler.sa_mask);  // one cleanup at a time on this thread
      handler.sa_flags = SA_RESTART;
      sigaction(sig, &handler, nullptr);
    }
  });
}

}  // namespace

int track_temporary(const std::filesystem::path& file) {
  install_handler_once();
  std::error_code ec;
  const std::filesystem::path absolute = std::filesystem::absolute(file, ec);
  char* copy = strdup((ec ? file : absolute).c_str());
  if (copy == nullptr) return -1;
  for (std::size_t i = 0; i < kTemporarySlots; ++i) {
    char* expected = nullptr;
    if (g_temporaries[i].compare_exchange_strong(expected, copy)) return static_cast<int>(i);
  }
  std::free(copy);
  return -1;
}

void untrack_temporary(int slot) {
  if (slot < 0 || static_cast<std::size_t>(slot) >= kTemporarySlots) return;
  char* path = g_temporaries[slot].exchange(nullptr);
  while (g_handlers_running.load() != 0) sched_yield();  // a handler may be reading it
  std::free(path);
}

void track_child(pid_t pid) {
  install_handler_once();
  for (std::atomic<pid_t>& slot : g_children) {
    pid_t expected = 0;
    if (slot.compare_exchange_strong(expected, pid)) return;
  }
}

void untrack_child(pid_t pid) {
  for (std::atomic<pid_t>& slot : g_children) {
    pid_t expected = pid;
    if (slot.compare_exchange_strong(expected, 0)) return;
  }
}

void remove_everything_tracked() noexcept {
  const int saved_errno = errno;
  g_handlers_running.fetch_add(1);
  // Children first: a renderer still running could create its output again.
  for (std::atomic<pid_t>& slot : g_children) {
    const pid_t pid = slot.exchange(0);
    if (pid <= 0) continue;
    kill(pid, SIGKILL);
    while (waitpid(pid, nullptr, 0) < 0 && errno == EINTR) {
    }
  }
  for (std::atomic<char*>& slot : g_temporaries) {
    const char* path = slot.load();
    if (path != nullptr) unlink(path);
  }
  g_handlers_running.fetch_sub(1);
  errno = saved_errno;
}

}  // namespace imb::cleanup
