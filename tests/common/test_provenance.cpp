// tools/common/provenance: the commit a binary reports is the one it was
// built from, recorded at every build (not once at configure time, which
// went stale on the next commit), and the CPU name is read one way.
#include <gtest/gtest.h>

#include <fstream>
#include <string>

#include "tools/common/provenance.hpp"
#include "tools/common/run_program.hpp"

namespace imb {
namespace {

TEST(Provenance, BuildCommitIsTheCheckoutsHead) {
  const auto head = program_first_line({"git", "-C", IMBRT_SOURCE_DIR, "rev-parse", "--short", "HEAD"});
  if (!head) GTEST_SKIP() << "not a git checkout (or no git): the commit is \"unknown\"";
  EXPECT_EQ(std::string(build_commit()), *head) << "rebuild: the binary predates the checkout's HEAD";
}

TEST(Provenance, CpuModelIsTheModelNameLine) {
  std::ifstream in("/proc/cpuinfo");
  std::string line;
  while (std::getline(in, line) && line.rfind("model name", 0) != 0) {
  }
  if (line.empty()) {
    EXPECT_EQ(cpu_model(), "unknown");
    return;
  }
  EXPECT_EQ(line.substr(line.find(':') + 2), cpu_model());
  EXPECT_EQ(cpu_model().find_first_of(" :"), cpu_model().find(' '));  // no leading ": "
}

}  // namespace
}  // namespace imb
