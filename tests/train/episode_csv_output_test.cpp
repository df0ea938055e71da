// episodes.csv is written row by row while a run trains, so it cannot be
// staged; it still follows the output policy (docs/cli.md): a regular file
// only, and a lost row fails the run instead of leaving a silently short file.
#include <gtest/gtest.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <csignal>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>

#include "tools/train/run_output.hpp"

namespace imb::train {
namespace {
namespace fs = std::filesystem;

fs::path fresh_dir(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("imb_episode_csv_" + name + "_" + std::to_string(getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

TEST(EpisodeCsvOutput, ASymbolicLinkIsRefusedAndItsFileKept) {
  const fs::path dir = fresh_dir("symlink");
  std::ofstream(dir / "elsewhere.csv") << "keep";
  fs::create_symlink("elsewhere.csv", dir / "episodes.csv");
  try {
    EpisodeCsv csv(dir / "episodes.csv", "episode,length");
    ADD_FAILURE() << "wrote through a symbolic link";
  } catch (const std::runtime_error& e) {
    const std::string expected = "cannot write " + (dir / "episodes.csv").string() + ": is a symbolic link";
    EXPECT_EQ(std::string(e.what()).rfind(expected, 0), 0u) << e.what();
  }
  std::stringstream kept;
  kept << std::ifstream(dir / "elsewhere.csv").rdbuf();
  EXPECT_EQ(kept.str(), "keep");
  fs::remove_all(dir);
}

TEST(EpisodeCsvOutput, ARowThatCannotBeWrittenFailsTheRun) {
  const fs::path dir = fresh_dir("full");
  const pid_t pid = fork();
  if (pid == 0) {
    // Files limited to 1 KiB: the disk is "full" after a few rows.
    std::signal(SIGXFSZ, SIG_IGN);
    const rlimit limit{1024, 1024};
    setrlimit(RLIMIT_FSIZE, &limit);
    try {
      EpisodeCsv csv(dir / "episodes.csv", "episode,length");
      for (int i = 0; i < 1000; ++i) csv.write_row(std::to_string(i) + ",200");
    } catch (const std::runtime_error& e) {
      _exit(std::string(e.what()).rfind("cannot write " + (dir / "episodes.csv").string() + ": File too large", 0) == 0
                ? 0
                : 2);
    }
    _exit(1);  // every row "written"
  }
  int status = 0;
  ASSERT_EQ(waitpid(pid, &status, 0), pid);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 0) << "1: the lost rows went unnoticed; 2: the error did not name the file";
  fs::remove_all(dir);
}

}  // namespace
}  // namespace imb::train
