#include "tools/common/run_program.hpp"

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>

extern char** environ;

namespace imb {
namespace {

// posix_spawn file actions, released on every path out.
struct SpawnActions {
  posix_spawn_file_actions_t actions;
  SpawnActions() { posix_spawn_file_actions_init(&actions); }
  ~SpawnActions() { posix_spawn_file_actions_destroy(&actions); }
  SpawnActions(const SpawnActions&) = delete;
  SpawnActions& operator=(const SpawnActions&) = delete;
};

std::vector<char*> c_argv(const std::vector<std::string>& args) {
  std::vector<char*> argv;
  for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  return argv;
}

// The exit status of a finished program; 128 + signal; -1 if it cannot be waited for.
int exit_status_of(pid_t pid) {
  int status = 0;
  try {
    status = wait_for(pid);
  } catch (const std::runtime_error&) {
    return -1;
  }
  if (WIFEXITED(status)) return WEXITSTATUS(status);
  if (WIFSIGNALED(status)) return 128 + WTERMSIG(status);
  return -1;
}

std::string drain(int fd) {
  std::string out;
  char buf[4096];
  for (;;) {
    const ssize_t n = read(fd, buf, sizeof buf);
    if (n > 0) {
      out.append(buf, static_cast<std::size_t>(n));
    } else if (n == 0 || errno != EINTR) {
      return out;
    }
  }
}

}  // namespace

ProgramRun run_program(const std::vector<std::string>& argv, const std::filesystem::path& working_dir,
                       bool capture_output, ErrorOutput errors) {
  if (argv.empty() || argv.front().empty()) throw std::invalid_argument("run_program: no program given");
  std::vector<char*> args = c_argv(argv);

  SpawnActions fa;
  if (!working_dir.empty()) posix_spawn_file_actions_addchdir_np(&fa.actions, working_dir.c_str());
  if (errors == ErrorOutput::discarded)
    posix_spawn_file_actions_addopen(&fa.actions, STDERR_FILENO, "/dev/null", O_WRONLY, 0);
  int pipe_fds[2] = {-1, -1};
  if (capture_output) {
    if (pipe2(pipe_fds, O_CLOEXEC) != 0) return {};
    posix_spawn_file_actions_adddup2(&fa.actions, pipe_fds[1], STDOUT_FILENO);
  }
  pid_t pid = 0;
  const int rc = posix_spawnp(&pid, args[0], &fa.actions, nullptr, args.data(), environ);
  ProgramRun run;
  if (capture_output) {
    close(pipe_fds[1]);
    if (rc == 0) run.output = drain(pipe_fds[0]);
    close(pipe_fds[0]);
  }
  if (rc != 0) return run;
  // glibc's posix_spawnp reports a failed chdir or exec as its own error,
  // so a pid means the program itself ran.
  run.started = true;
  run.exit_status = exit_status_of(pid);
  return run;
}

std::optional<std::string> program_first_line(const std::vector<std::string>& argv,
                                              const std::filesystem::path& working_dir) {
  const ProgramRun run = run_program(argv, working_dir, true, ErrorOutput::discarded);
  if (!run.succeeded()) return std::nullopt;
  std::string line = run.output.substr(0, run.output.find('\n'));
  while (!line.empty() && (line.back() == '\r' || line.back() == ' ')) line.pop_back();
  return line;
}

// fork + exec, not posix_spawn: the child must ask, before exec, to die with
// its parent (PR_SET_PDEATHSIG), so a killed `imb sweep` -- even by SIGKILL,
// which it cannot forward -- leaves no `imb train` running. Between fork and
// exec only async-signal-safe calls; a failed exec reports errno through a
// close-on-exec pipe, so "cannot start" is still the caller's exception.
pid_t spawn_logged(const std::vector<std::string>& args, const std::filesystem::path& log) {
  if (args.empty() || args.front().empty()) throw std::invalid_argument("spawn_logged: no program given");
  auto argv = c_argv(args);
  const std::string log_path = log.string();
  int report[2] = {-1, -1};
  if (pipe2(report, O_CLOEXEC) != 0) throw std::runtime_error(std::string("pipe: ") + std::strerror(errno));
  const pid_t parent = ::getpid();
  const pid_t pid = ::fork();
  if (pid < 0) {
    const int err = errno;
    close(report[0]);
    close(report[1]);
    throw std::runtime_error("cannot start " + args[0] + ": fork: " + std::strerror(err));
  }
  if (pid == 0) {
    int err = 0;
    // Its own process group: the parent signals the run and whatever it starts as one.
    setpgid(0, 0);
    if (prctl(PR_SET_PDEATHSIG, SIGTERM) != 0 || getppid() != parent) _exit(127);  // parent already gone
    const int out = open(log_path.c_str(), O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC, 0644);
    const int in = open("/dev/null", O_RDONLY | O_CLOEXEC);
    if (out < 0 || in < 0 || dup2(in, STDIN_FILENO) < 0 || dup2(out, STDOUT_FILENO) < 0 ||
        dup2(out, STDERR_FILENO) < 0) {
      err = errno;
    } else {
      execv(argv[0], argv.data());
      err = errno;
    }
    [[maybe_unused]] const ssize_t n = write(report[1], &err, sizeof err);
    _exit(127);
  }
  close(report[1]);
  int err = 0;
  ssize_t n = 0;
  while ((n = read(report[0], &err, sizeof err)) < 0 && errno == EINTR) {
  }
  close(report[0]);
  if (n == static_cast<ssize_t>(sizeof err)) {
    waitpid(pid, nullptr, 0);
    throw std::runtime_error("cannot start " + args[0] + ": " + std::strerror(err));
  }
  return pid;
}

int wait_for(pid_t pid) {
  int status = 0;
  while (waitpid(pid, &status, 0) < 0) {
    if (errno != EINTR) throw std::runtime_error(std::string("waitpid: ") + std::strerror(errno));
  }
  return status;
}

std::string describe_wait_status(int status) {
  if (WIFEXITED(status)) return "exit code " + std::to_string(WEXITSTATUS(status));
  if (WIFSIGNALED(status)) return std::string("killed by signal ") + strsignal(WTERMSIG(status));
  return "status " + std::to_string(status);
}

}  // namespace imb
