// tools/common/folder_lock.hpp: one command at a time per output folder, and
// run_program's spawn_logged: the children of `imb sweep` die with it.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <string>
#include <thread>

#include "tools/common/folder_lock.hpp"
#include "tools/common/run_program.hpp"
#include "tests/support/test_files.hpp"

using imb_test::fresh_dir;

namespace {

namespace fs = std::filesystem;
using imb::FolderBusy;
using imb::FolderLock;

TEST(FolderLock, ASecondLockFailsNamingTheFolderAndTheHolder) {
  const fs::path dir = fresh_dir("lock_twice") / "out";
  {
    const FolderLock first(dir);
    EXPECT_TRUE(fs::is_directory(dir));
    EXPECT_EQ(FolderLock::holder(dir), ::getpid());
    try {
      const FolderLock second(dir);
      ADD_FAILURE() << "a second lock was granted";
    } catch (const FolderBusy& e) {
      EXPECT_EQ(std::string(e.what()), dir.string() + " is in use by another imb (pid " + std::to_string(::getpid()) + ")");
    }
    // Another process is refused too, and its holder() sees this one.
    const pid_t child = fork();
    if (child == 0) {
      bool refused = false;
      try {
        const FolderLock other(dir);
      } catch (const FolderBusy&) {
        refused = true;
      }
      _exit(refused && FolderLock::holder(dir) == getppid() ? 0 : 1);
    }
    int status = 0;
    waitpid(child, &status, 0);
    EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0);
  }
  EXPECT_FALSE(FolderLock::holder(dir).has_value());
  EXPECT_FALSE(fs::exists(dir)) << "the lock created the folder and it stayed empty";
  const FolderLock again(dir);  // free again
}

TEST(FolderLock, ReleasedAlsoWhenTheHolderIsKilled) {
  const fs::path dir = fresh_dir("lock_killed");
  int ready[2];
  ASSERT_EQ(pipe(ready), 0);
  const pid_t child = fork();
  if (child == 0) {
    const FolderLock lock(dir);
    const char c = 'x';
    [[maybe_unused]] const auto n = write(ready[1], &c, 1);
    pause();
    _exit(0);
  }
  char c = 0;
  ASSERT_EQ(read(ready[0], &c, 1), 1);
  EXPECT_EQ(FolderLock::holder(dir), child);
  EXPECT_THROW(FolderLock{dir}, FolderBusy);
  kill(child, SIGKILL);
  waitpid(child, nullptr, 0);
  EXPECT_TRUE(fs::exists(dir / imb::kFolderLockFile)) << "a killed holder cannot clean up";
  EXPECT_FALSE(FolderLock::holder(dir).has_value()) << "but its lock is gone";
  const FolderLock mine(dir);
  EXPECT_EQ(FolderLock::holder(dir), ::getpid());
  EXPECT_TRUE(fs::exists(dir)) << "a folder the lock did not create stays";
}

bool finished(pid_t pid) {
  std::ifstream in("/proc/" + std::to_string(pid) + "/stat");
  const std::string stat((std::istreambuf_iterator<char>(in)), {});
  const std::size_t close = stat.rfind(')');
  return close == std::string::npos || close + 2 >= stat.size() || stat[close + 2] == 'Z';
}

// A child of spawn_logged leads its own process group and dies with its parent,
// even when the parent is killed by SIGKILL.
TEST(SpawnLogged, TheChildDiesWithItsParent) {
  const fs::path dir = fresh_dir("spawn_orphan");
  int report[2];
  ASSERT_EQ(pipe(report), 0);
  const pid_t parent = fork();
  if (parent == 0) {
    const pid_t pid = imb::spawn_logged({"/bin/sleep", "60"}, dir / "log");
    [[maybe_unused]] const auto n = write(report[1], &pid, sizeof pid);
    pause();
    _exit(0);
  }
  pid_t sleeper = 0;
  ASSERT_EQ(read(report[0], &sleeper, sizeof sleeper), static_cast<ssize_t>(sizeof sleeper));
  EXPECT_EQ(getpgid(sleeper), sleeper);
  kill(parent, SIGKILL);
  waitpid(parent, nullptr, 0);
  bool gone = false;
  for (int i = 0; i < 250 && !gone; ++i) {
    gone = finished(sleeper);
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  if (!gone) kill(sleeper, SIGKILL);
  EXPECT_TRUE(gone) << "the child outlived its killed parent";
}

TEST(SpawnLogged, AProgramThatCannotStartIsAnError) {
  const fs::path dir = fresh_dir("spawn_missing");
  EXPECT_THROW(imb::spawn_logged({(dir / "no-such-program").string()}, dir / "log"), std::runtime_error);
  const pid_t pid = imb::spawn_logged({"/bin/sh", "-c", "echo out; echo err >&2; exit 3"}, dir / "log");
  EXPECT_EQ(imb::describe_wait_status(imb::wait_for(pid)), "exit code 3");
  std::ifstream in(dir / "log");
  const std::string log((std::istreambuf_iterator<char>(in)), {});
  EXPECT_EQ(log, "out\nerr\n");
}

}  // namespace
