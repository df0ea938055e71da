#pragma once
// Test-only: runs the built `imb` (path from the build, IMB_EXE) through the
// shell and captures its exit code and combined output.
#include <sys/wait.h>

#include <cstdio>
#include <string>

namespace imb::test {

struct CommandResult {
  int exit_code = -1;
  std::string output;  // stdout and stderr, interleaved
};

// `shell_prefix` runs first in the same shell, e.g. a resource limit the imb
// process and its children inherit.
inline CommandResult run_imb(const std::string& args, const std::string& shell_prefix = "") {
  CommandResult r;
  const std::string command = shell_prefix + std::string("'") + IMB_EXE + "' " + args + " 2>&1";
  FILE* p = popen(command.c_str(), "r");
  if (!p) return r;
  char buf[4096];
  for (std::size_t n; (n = std::fread(buf, 1, sizeof buf, p)) > 0;) r.output.append(buf, n);
  const int status = pclose(p);
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

// A failure no up-front check can foresee: files limited to 8 KiB (16 blocks
// of 512 B, POSIX sh), so a run dies of SIGXFSZ when it writes its first blob
// (37,868 B), as on a full disk or quota; the sweep's own files are smaller.
inline const std::string kRunsCannotWriteBlobs = "ulimit -f 16; ";

}  // namespace imb::test
