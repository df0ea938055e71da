#pragma once
// The `imb train` children of `imb sweep`: started without a shell (an argv
// array), output to a log file, waited for by pid so several run at once.
// (tools/common/run_program.hpp runs one program to completion; this is the
// concurrent, logged counterpart.)
#include <sys/types.h>

#include <filesystem>
#include <string>
#include <vector>

namespace imb {

// Starts argv[0] (a path, not looked up in PATH) with stdin from /dev/null and
// stdout + stderr appended to `log`. Throws std::runtime_error if it cannot start.
pid_t spawn_logged(const std::vector<std::string>& argv, const std::filesystem::path& log);

// Waits for `pid`; returns its raw wait status (retries on EINTR).
int wait_for(pid_t pid);

// "exit code 3", "killed by signal Killed", for messages.
std::string describe_wait_status(int status);

}  // namespace imb
