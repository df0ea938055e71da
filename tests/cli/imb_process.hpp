#pragma once
// The built `imb` run as a user runs it, for the tests in tests/cli: no shell,
// stdin from /dev/null, stdout and stderr captured in files of the test's own
// folder. Each test target defines IMB_EXECUTABLE and IMB_TEST_TMP_DIR.
#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>
#include "tests/support/test_files.hpp"

extern char** environ;

namespace imb_test {
namespace fs = std::filesystem;

struct CliRun {
  int exit_code = -1;  // -1: killed by a signal or by the timeout
  bool timed_out = false;
  double seconds = 0;
  std::string out, err;
};

struct RunOptions {
  bool in_dir = false;    // run with `dir` as the working folder (relative paths resolve there)
  double timeout_s = 300;  // then SIGKILL: a command that blocks fails its test instead of hanging CI
};

// Runs `imb args…`; its stdout and stderr are dir/stdout.txt and dir/stderr.txt.
inline CliRun imb(const std::vector<std::string>& args, const fs::path& dir, RunOptions options = {}) {
  using Clock = std::chrono::steady_clock;
  const fs::path out = dir / "stdout.txt", err = dir / "stderr.txt";
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, STDIN_FILENO, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_addopen(&actions, STDERR_FILENO, err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  if (options.in_dir) posix_spawn_file_actions_addchdir_np(&actions, dir.c_str());
  std::vector<std::string> all{IMB_EXECUTABLE};
  all.insert(all.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (std::string& a : all) argv.push_back(a.data());
  argv.push_back(nullptr);
  CliRun r;
  pid_t pid = 0;
  const Clock::time_point start = Clock::now();
  const int rc = posix_spawn(&pid, IMB_EXECUTABLE, &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (rc != 0) return r;
  int status = 0;
  while (waitpid(pid, &status, WNOHANG) == 0) {
    if (std::chrono::duration<double>(Clock::now() - start).count() > options.timeout_s) {
      r.timed_out = true;
      kill(pid, SIGKILL);
      waitpid(pid, &status, 0);
      break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  r.seconds = std::chrono::duration<double>(Clock::now() - start).count();
  r.exit_code = !r.timed_out && WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.out = slurp(out);
  r.err = slurp(err);
  return r;
}

}  // namespace imb_test
