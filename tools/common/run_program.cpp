#include "tools/common/run_program.hpp"

#include <fcntl.h>
#include <sys/prctl.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <csignal>
#include <cstdlib>
#include <cstring>
#include <stdexcept>

#include "tools/common/cleanup_on_signal.hpp"

extern char** environ;

namespace imb {
namespace {

// How a child's standard streams are set up; everything is prepared before
// fork, so the child only makes async-signal-safe calls before exec.
struct ChildSetup {
  std::vector<std::string> candidates;  // argv[0], or its PATH lookups in order (as execvp)
  std::vector<std::string> args;
  std::string working_dir;              // empty: the parent's
  std::string stdout_stderr_log;        // non-empty: both appended to it, stdin from /dev/null
  bool discard_stderr = false;
  int stdout_pipe = -1;                 // write end of a pipe, or -1
  int death_signal = SIGKILL;           // sent to the child when imb dies (PR_SET_PDEATHSIG)
  bool own_process_group = false;       // the parent signals the child and whatever it starts as one
};

std::vector<std::string> lookup_candidates(const std::string& program, bool use_path) {
  if (!use_path || program.find('/') != std::string::npos) return {program};
  const char* path = std::getenv("PATH");
  const std::string dirs = path != nullptr && *path != '\0' ? path : "/bin:/usr/bin";
  std::vector<std::string> out;
  for (std::size_t start = 0;;) {
    const std::size_t colon = dirs.find(':', start);
    const std::string dir = dirs.substr(start, colon - start);
    out.push_back((dir.empty() ? "." : dir) + "/" + program);
    if (colon == std::string::npos) return out;
    start = colon + 1;
  }
}

[[noreturn]] void child_fail(int report_fd, int error) {
  while (::write(report_fd, &error, sizeof error) < 0 && errno == EINTR) {
  }
  _exit(127);
}

// In the child, between fork and exec: nothing that allocates or locks.
[[noreturn]] void exec_child(const ChildSetup& s, char* const* argv, pid_t parent, int report_fd) {
  // Dies with imb, even by SIGKILL; the check closes the race with a parent that died before prctl.
  if (prctl(PR_SET_PDEATHSIG, s.death_signal) != 0 || getppid() != parent) _exit(127);
  if (s.own_process_group) setpgid(0, 0);
  struct sigaction dfl {};
  dfl.sa_handler = SIG_DFL;
  for (const int sig : {SIGINT, SIGTERM, SIGHUP, SIGPIPE}) {
    struct sigaction current {};
    if (sigaction(sig, nullptr, &current) == 0 && current.sa_handler != SIG_IGN) sigaction(sig, &dfl, nullptr);
  }
  sigset_t none;
  sigemptyset(&none);
  sigprocmask(SIG_SETMASK, &none, nullptr);
  if (!s.stdout_stderr_log.empty()) {
    const int in = open("/dev/null", O_RDONLY);
    const int log = open(s.stdout_stderr_log.c_str(), O_WRONLY | O_CREAT | O_APPEND, 0644);
    if (in < 0 || log < 0) child_fail(report_fd, errno);
    if (dup2(in, STDIN_FILENO) < 0 || dup2(log, STDOUT_FILENO) < 0 || dup2(log, STDERR_FILENO) < 0)
      child_fail(report_fd, errno);
  }
  if (s.discard_stderr) {
    const int null = open("/dev/null", O_WRONLY);
    if (null < 0 || dup2(null, STDERR_FILENO) < 0) child_fail(report_fd, errno);
  }
  if (s.stdout_pipe >= 0 && dup2(s.stdout_pipe, STDOUT_FILENO) < 0) child_fail(report_fd, errno);
  if (!s.working_dir.empty() && chdir(s.working_dir.c_str()) != 0) child_fail(report_fd, errno);
  int error = ENOENT;
  for (const std::string& c : s.candidates) {
    execve(c.c_str(), argv, environ);
    if (errno != ENOENT && errno != ENOTDIR) error = errno;  // as execvp: EACCES wins over "not found"
  }
  child_fail(report_fd, error);
}

// Starts the child; returns its pid, or -errno when it could not be started
// (fork failed, or the exec or a redirection failed in the child).
pid_t start_child(const ChildSetup& s, bool track) {
  std::vector<char*> argv;
  for (const std::string& a : s.args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  int report[2];
  if (pipe2(report, O_CLOEXEC) != 0) return -errno;
  // No signal handler may run in the child before exec, nor between fork and
  // track_child in the parent (the handler would miss the child).
  sigset_t all, saved;
  sigfillset(&all);
  pthread_sigmask(SIG_SETMASK, &all, &saved);
  const pid_t parent = getpid();
  const pid_t pid = fork();
  if (pid == 0) {
    close(report[0]);
    exec_child(s, argv.data(), parent, report[1]);
  }
  const int fork_errno = errno;
  if (pid > 0 && s.own_process_group) setpgid(pid, pid);  // both sides: no race with an early killpg
  if (pid > 0 && track) cleanup::track_child(pid);
  pthread_sigmask(SIG_SETMASK, &saved, nullptr);
  close(report[1]);
  if (pid < 0) {
    close(report[0]);
    return -fork_errno;
  }
  int child_error = 0;
  ssize_t n;
  while ((n = read(report[0], &child_error, sizeof child_error)) < 0 && errno == EINTR) {
  }
  close(report[0]);
  if (n <= 0) return pid;  // the exec closed the pipe: the program runs
  if (track) cleanup::untrack_child(pid);
  wait_for(pid);
  return -(child_error != 0 ? child_error : ENOEXEC);
}

// The exit status of a finished program; 128 + signal; -1 if it cannot be waited for.
int exit_status_of(pid_t pid) {
  // Waited for without reaping first, so the pid cannot be reused while the
  // signal handler may still kill it.
  siginfo_t info{};
  while (waitid(P_PID, static_cast<id_t>(pid), &info, WEXITED | WNOWAIT) != 0 && errno == EINTR) {
  }
  cleanup::untrack_child(pid);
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
  ChildSetup s;
  s.candidates = lookup_candidates(argv.front(), true);
  s.args = argv;
  s.working_dir = working_dir.string();
  s.discard_stderr = errors == ErrorOutput::discarded;
  int pipe_fds[2] = {-1, -1};
  if (capture_output) {
    if (pipe2(pipe_fds, O_CLOEXEC) != 0) return {};
    s.stdout_pipe = pipe_fds[1];
  }
  const pid_t pid = start_child(s, /*track=*/true);
  ProgramRun run;
  if (capture_output) {
    close(pipe_fds[1]);
    if (pid > 0) run.output = drain(pipe_fds[0]);
    close(pipe_fds[0]);
  }
  if (pid <= 0) return run;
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

pid_t spawn_logged(const std::vector<std::string>& args, const std::filesystem::path& log) {
  if (args.empty() || args.front().empty()) throw std::invalid_argument("spawn_logged: no program given");
  ChildSetup s;
  s.candidates = lookup_candidates(args.front(), false);
  s.args = args;
  s.stdout_stderr_log = log.string();
  s.death_signal = SIGTERM;  // an `imb train` child removes its own temporaries
  s.own_process_group = true;
  const pid_t pid = start_child(s, /*track=*/false);
  if (pid < 0) throw std::runtime_error("cannot start " + args[0] + ": " + std::strerror(-pid));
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
