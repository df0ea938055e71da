#pragma once
// Runs an external program (gnuplot, git, …) without a shell: the arguments
// go to the program exactly as given, so a path holding quotes, `;` or `$`
// is only ever a path. Looked up on PATH like execvp.
//
// No child outlives imb (docs/cli.md, "Output policy"): every child is
// started with PR_SET_PDEATHSIG, so it gets a signal when imb ends however it
// ends, SIGKILL included (run_program's: SIGKILL; spawn_logged's: SIGTERM, so
// an `imb train` child can remove its temporaries). A run_program child is
// also killed and reaped by imb's signal handler before it removes the
// temporaries (cleanup_on_signal.hpp), so a renderer cannot write one again.
// The death signal comes from the *thread* that started the child: start a
// spawn_logged child from a thread that outlives it (the main thread).
#include <sys/types.h>

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace imb {

struct ProgramRun {
  bool started = false;  // false: the program could not be run (not found, not executable)
  int exit_status = -1;  // the program's exit status; 128 + signal if a signal ended it
  std::string output;    // its standard output, when captured
  bool succeeded() const { return started && exit_status == 0; }
};

enum class ErrorOutput { shown, discarded };

// `argv[0]` is the program. Runs it in `working_dir` (empty: the current
// directory), waits for it, and captures its standard output when asked;
// standard error stays the caller's unless discarded. Throws
// std::invalid_argument on an empty argv.
ProgramRun run_program(const std::vector<std::string>& argv, const std::filesystem::path& working_dir = {},
                       bool capture_output = false, ErrorOutput errors = ErrorOutput::shown);

// The first line of a program's standard output, if it ran and succeeded; a
// query, so the program's standard error is discarded.
std::optional<std::string> program_first_line(const std::vector<std::string>& argv,
                                              const std::filesystem::path& working_dir = {});

// The concurrent, logged counterpart (the `imb train` children of `imb sweep`):
// starts argv[0] (a path, not looked up in PATH) with stdin from /dev/null and
// stdout + stderr appended to `log`, and returns at once. The child leads its
// own process group (kill(-pid, sig) reaches it and what it starts) and gets
// SIGTERM when the calling thread dies, however it dies. Throws
// std::runtime_error if it cannot start.
pid_t spawn_logged(const std::vector<std::string>& argv, const std::filesystem::path& log);

// Waits for `pid`; returns its raw wait status (retries on EINTR). Throws
// std::runtime_error when waitpid fails.
int wait_for(pid_t pid);

// "exit code 3", "killed by signal Killed", for messages.
std::string describe_wait_status(int status);

}  // namespace imb
