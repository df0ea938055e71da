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

inline CommandResult run_imb(const std::string& args) {
  CommandResult r;
  const std::string command = std::string("'") + IMB_EXE + "' " + args + " 2>&1";
  FILE* p = popen(command.c_str(), "r");
  if (!p) return r;
  char buf[4096];
  for (std::size_t n; (n = std::fread(buf, 1, sizeof buf, p)) > 0;) r.output.append(buf, n);
  const int status = pclose(p);
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

}  // namespace imb::test
