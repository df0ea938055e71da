// tools/common/run_program: programs run without a shell, so hostile
// arguments stay arguments; the working directory, exit status and output
// come back as given.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <csignal>
#include <filesystem>
#include <thread>

#include "tools/common/run_program.hpp"

namespace imb {
namespace {

namespace fs = std::filesystem;

const std::string kHostile = "a'; touch X; echo '";

fs::path fresh_dir(const std::string& tag) {
  const fs::path dir = fs::temp_directory_path() / ("imbrt_run_program_" + tag);
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

TEST(RunProgram, HostileArgumentIsOneArgumentAndRunsNothing) {
  const fs::path dir = fresh_dir("hostile");
  const ProgramRun run = run_program({"touch", kHostile}, dir);
  ASSERT_TRUE(run.succeeded());
  EXPECT_TRUE(fs::exists(dir / kHostile));
  EXPECT_FALSE(fs::exists(dir / "X"));
  EXPECT_FALSE(fs::exists(dir / "a"));
}

TEST(RunProgram, WorkingDirectoryMayHoldQuotesAndSpaces) {
  const fs::path dir = fresh_dir("cwd") / "it's a $dir; true";
  fs::create_directories(dir);
  const std::optional<std::string> pwd = program_first_line({"pwd"}, dir);
  ASSERT_TRUE(pwd.has_value());
  EXPECT_EQ(fs::path(*pwd), fs::canonical(dir));
}

TEST(RunProgram, ExitStatusAndMissingProgramAreReported) {
  const ProgramRun failed = run_program({"false"});
  EXPECT_TRUE(failed.started);
  EXPECT_EQ(failed.exit_status, 1);
  EXPECT_FALSE(failed.succeeded());
  const ProgramRun missing = run_program({"imbrt-no-such-program-here"});
  EXPECT_FALSE(missing.started);
  EXPECT_FALSE(missing.succeeded());
  EXPECT_FALSE(run_program({"true"}, fs::temp_directory_path() / "imbrt-no-such-dir").succeeded());
}

TEST(RunProgram, QueriesDiscardTheProgramsErrors) {
  testing::internal::CaptureStderr();
  EXPECT_FALSE(program_first_line({"sh", "-c", "echo noise >&2; exit 1"}).has_value());
  EXPECT_EQ(testing::internal::GetCapturedStderr(), "");
}

TEST(RunProgram, OutputIsCaptured) {
  EXPECT_EQ(program_first_line({"echo", "one", "two"}).value_or(""), "one two");
  EXPECT_EQ(run_program({"printf", "%s|", kHostile}, {}, true).output, kHostile + "|");
}

// A renderer must not outlive imb (an orphaned gnuplot writing on after imb
// died): for each way imb can die, a child "imb" runs a program that would
// leave a file after a second; imb is killed first.
TEST(RunProgram, TheProgramDiesWithItsParent) {
  const fs::path dir = fresh_dir("orphan");
  for (const int sig : {SIGKILL, SIGTERM, SIGINT}) {
    const fs::path late = dir / ("late-" + std::to_string(sig));
    const pid_t imb = fork();
    if (imb == 0) {
      run_program({"sh", "-c", "sleep 1; touch \"$0\"", late.string()});
      _exit(0);
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(300));
    kill(imb, sig);
    int status = 0;
    ASSERT_EQ(waitpid(imb, &status, 0), imb);
    EXPECT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == sig) << "status " << status;
    std::this_thread::sleep_for(std::chrono::milliseconds(1500));
    EXPECT_FALSE(fs::exists(late)) << "the program ran on after its parent died of signal " << sig;
  }
}

}  // namespace
}  // namespace imb
