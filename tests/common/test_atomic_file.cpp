// tools/common/atomic_file.hpp: every output appears complete, or none changes.
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <sys/sysmacros.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "tools/common/atomic_file.hpp"
#include "tests/support/test_files.hpp"

using imb_test::slurp;
using imb_test::fresh_dir;

namespace {

namespace fs = std::filesystem;

std::vector<std::string> entries(const fs::path& dir) {
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(dir)) names.push_back(e.path().filename().string());
  std::sort(names.begin(), names.end());
  return names;
}

// The message a failure throws, "" when there is none.
template <typename Action>
std::string error_of(Action&& action) {
  try {
    action();
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "";
}

TEST(AtomicFile, ReplacesTheTargetAndLeavesNoTemporary) {
  const fs::path dir = fresh_dir("AtomicFileReplace");
  std::ofstream(dir / "out.txt") << "old, and longer than the new text";
  const std::string text("new\0bytes", 9);  // binary content, written as given
  imb::write_file_atomically(dir / "out.txt", text);
  EXPECT_EQ(slurp(dir / "out.txt"), text);
  EXPECT_EQ(entries(dir), std::vector<std::string>{"out.txt"});
}

TEST(AtomicFile, AnUnwritableTargetIsNamedWithTheReason) {
  const fs::path dir = fresh_dir("AtomicFileMissingFolder");
  const fs::path target = dir / "missing" / "out.txt";
  const std::string what = error_of([&] { imb::write_file_atomically(target, "text"); });
  EXPECT_EQ(what, "cannot write " + target.string() + ": No such file or directory");
  EXPECT_TRUE(entries(dir).empty());
}

TEST(AtomicFile, TheTemporaryIsHiddenInTheTargetsFolder) {
  const fs::path temp = imb::StagedFiles::temporary_name("dir/out.txt");
  EXPECT_EQ(temp.parent_path(), fs::path("dir"));
  EXPECT_EQ(temp.filename().string().rfind(".out.txt.tmp-", 0), 0u) << temp;
  EXPECT_NE(temp, imb::StagedFiles::temporary_name("dir/out.txt.tmp"));
}

TEST(StagedFiles, WritesEveryFileAndLeavesNoTemporaries) {
  const fs::path dir = fresh_dir("StagedOk");
  imb::StagedFiles out(dir);
  out.write("a.c", "alpha");
  out.write(dir / "a.h", "beta");  // an absolute path is taken as given
  EXPECT_TRUE(entries(dir).size() == 2 && !fs::exists(dir / "a.c")) << "renamed before commit";
  out.commit();
  EXPECT_EQ(slurp(dir / "a.c"), "alpha");
  EXPECT_EQ(slurp(dir / "a.h"), "beta");
  EXPECT_EQ(entries(dir), (std::vector<std::string>{"a.c", "a.h"}));
}

TEST(StagedFiles, AFailingSecondFileLeavesTheFirstUntouched) {
  const fs::path dir = fresh_dir("StagedFail");
  std::ofstream(dir / "a.c") << "old source";
  const std::string what = error_of([&] {
    imb::StagedFiles out;
    out.write(dir / "a.c", "new source");
    out.write(dir / "missing" / "a.h", "new header");  // its folder does not exist
    out.commit();
  });
  EXPECT_EQ(what.rfind("cannot write " + (dir / "missing" / "a.h").string() + ": ", 0), 0u) << what;
  EXPECT_EQ(slurp(dir / "a.c"), "old source");
  EXPECT_EQ(entries(dir), std::vector<std::string>{"a.c"});
}

TEST(StagedFiles, ADirectoryInATargetsPlaceIsRefusedBeforeAnyRename) {
  const fs::path dir = fresh_dir("StagedDir");
  fs::create_directory(dir / "a.h");
  const std::string what = error_of([&] {
    imb::StagedFiles out(dir);
    out.write("a.c", "source");
    out.write("a.h", "header");
    out.commit();
  });
  EXPECT_EQ(what, "cannot write " + (dir / "a.h").string() + ": is a directory");
  EXPECT_EQ(entries(dir), std::vector<std::string>{"a.h"});
}

TEST(StagedFiles, AnAdoptedFileThatNeverAppearedIsMissingAndNothingIsRenamed) {
  const fs::path dir = fresh_dir("StagedAdopt");
  const std::string what = error_of([&] {
    imb::StagedFiles out(dir);
    out.write("data.dat", "1 2\n");
    out.adopt("plot.png");  // the program that should have written it did not
    out.commit();
  });
  EXPECT_NE(what.find("output missing: "), std::string::npos) << what;
  EXPECT_NE(what.find("plot.png"), std::string::npos) << what;
  EXPECT_TRUE(entries(dir).empty());
}

TEST(StagedFiles, AnAdoptedTemporaryIsRenamedWithTheRest) {
  const fs::path dir = fresh_dir("StagedAdoptOk");
  imb::StagedFiles out(dir);
  out.adopt("plot.png");
  std::ofstream(dir / imb::StagedFiles::temporary_name("plot.png")) << "png";
  out.commit();
  EXPECT_EQ(slurp(dir / "plot.png"), "png");
  EXPECT_EQ(entries(dir), std::vector<std::string>{"plot.png"});
}

TEST(StagedFiles, AnUncommittedSetLeavesNothingBehind) {
  const fs::path dir = fresh_dir("StagedAbandoned");
  {
    imb::StagedFiles out(dir);
    out.write("a.txt", "a");
    out.adopt("b.png");
    std::ofstream(dir / imb::StagedFiles::temporary_name("b.png")) << "half";
  }
  EXPECT_TRUE(entries(dir).empty());
}

TEST(CheckFolderWritable, LeavesNoFolderItHadToCreate) {
  // A command proves its --out early and may still refuse an input later:
  // the proof must not leave an empty output folder behind.
  const fs::path root = fresh_dir("WritableOk");
  imb::check_folder_writable(root / "new" / "out");
  EXPECT_TRUE(entries(root).empty());
  fs::create_directory(root / "existing");
  imb::check_folder_writable(root / "existing");
  EXPECT_TRUE(fs::is_directory(root / "existing"));
  EXPECT_TRUE(entries(root / "existing").empty());
}

TEST(CheckFolderWritable, AFolderUnderARegularFileIsRefusedByName) {
  const fs::path dir = fresh_dir("WritableRefused");
  std::ofstream(dir / "file") << "x";
  const std::string what = error_of([&] { imb::check_folder_writable(dir / "file" / "out"); });
  EXPECT_NE(what.find((dir / "file" / "out").string()), std::string::npos) << what;
}

// The output policy: what is in a target's place is never replaced unless it
// is a regular file.

// A character device (as root, /dev/null's numbers) or, without the right to
// make one, a FIFO; returns what the file is for messages.
std::string make_special_file(const fs::path& file) {
  if (::mknod(file.c_str(), S_IFCHR | 0666, makedev(1, 3)) == 0) return "is a device node";
  EXPECT_EQ(::mkfifo(file.c_str(), 0666), 0) << file;
  return "is a FIFO";
}

TEST(OutputPolicy, ADeviceNodeTargetIsRefusedAndStaysOne) {
  const fs::path dir = fresh_dir("PolicyDevice");
  const std::string kind = make_special_file(dir / "n");
  const std::string what = error_of([&] { imb::write_file_atomically(dir / "n", "blob"); });
  EXPECT_EQ(what.rfind("cannot write " + (dir / "n").string() + ": " + kind, 0), 0u) << what;
  EXPECT_FALSE(fs::is_regular_file(dir / "n")) << "the node was replaced by a regular file";
  EXPECT_EQ(entries(dir), std::vector<std::string>{"n"});
}

TEST(OutputPolicy, AFifoTargetIsRefusedAndStaysOne) {
  const fs::path dir = fresh_dir("PolicyFifo");
  ASSERT_EQ(::mkfifo((dir / "f").c_str(), 0666), 0);
  const std::string what = error_of([&] {
    imb::StagedFiles out(dir);
    out.write("f", "data");
    out.commit();
  });
  EXPECT_EQ(what.rfind("cannot write " + (dir / "f").string() + ": is a FIFO", 0), 0u) << what;
  EXPECT_TRUE(fs::is_fifo(dir / "f"));
  EXPECT_EQ(entries(dir), std::vector<std::string>{"f"});
}

TEST(OutputPolicy, ASymbolicLinkTargetIsRefusedAndNeitherItNorItsFileChanges) {
  const fs::path dir = fresh_dir("PolicySymlink");
  std::ofstream(dir / "real.imb") << "keep";
  fs::create_symlink("real.imb", dir / "link.imb");
  fs::create_symlink("nowhere", dir / "dangling.imb");
  for (const char* target : {"link.imb", "dangling.imb"}) {
    const std::string what = error_of([&] { imb::write_file_atomically(dir / target, "new"); });
    EXPECT_EQ(what.rfind("cannot write " + (dir / target).string() + ": is a symbolic link", 0), 0u) << what;
    EXPECT_TRUE(fs::is_symlink(dir / target)) << target;
  }
  EXPECT_EQ(slurp(dir / "real.imb"), "keep");
  EXPECT_EQ(entries(dir), (std::vector<std::string>{"dangling.imb", "link.imb", "real.imb"}));
}

TEST(OutputPolicy, AFailedSetRemovesTheFolderItCreated) {
  const fs::path root = fresh_dir("PolicyCreatedFolder");
  {
    imb::StagedFiles out(root / "new" / "out");  // created at the first write
    out.write("a.txt", "a");
    EXPECT_TRUE(fs::is_directory(root / "new" / "out"));
  }  // never committed: a failure half-way
  EXPECT_TRUE(entries(root).empty());
}

// The pid of a process that has finished (and been reaped): nothing runs under it now.
pid_t dead_pid() {
  const pid_t pid = fork();
  if (pid == 0) _exit(0);
  int status = 0;
  waitpid(pid, &status, 0);
  return pid;
}

TEST(OutputPolicy, TheNextWriterRemovesTemporariesOfDeadProcesses) {
  // SIGKILL cannot be handled: what it leaves is removed by the next writer into the folder.
  const fs::path dir = fresh_dir("PolicyStale");
  const std::string dead = ".campaign.md.tmp-" + std::to_string(dead_pid());
  const std::string alive = ".other.md.tmp-" + std::to_string(getppid());  // another process's, still writing
  std::ofstream(dir / dead) << "half";
  std::ofstream(dir / alive) << "in progress";
  std::ofstream(dir / ".hidden.tmp-notapid") << "not a temporary";
  imb::write_file_atomically(dir / "x.txt", "x");
  EXPECT_EQ(entries(dir), (std::vector<std::string>{".hidden.tmp-notapid", alive, "x.txt"}));
}

TEST(OutputPolicy, ASignalRemovesTheTemporariesAndEndsTheProcessAsTheSignalWould) {
  const fs::path dir = fresh_dir("PolicySignal");
  for (const int sig : {SIGINT, SIGTERM}) {
    const pid_t pid = fork();
    if (pid == 0) {
      imb::StagedFiles out(dir);
      out.write("campaign.md", "text");
      out.adopt("blackout.png");
      std::ofstream(dir / imb::StagedFiles::temporary_name("blackout.png")) << "half a png";
      std::raise(sig);
      _exit(0);  // not reached: the signal ends the process
    }
    int status = 0;
    ASSERT_EQ(waitpid(pid, &status, 0), pid);
    EXPECT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == sig) << "status " << status;
    EXPECT_TRUE(entries(dir).empty()) << "signal " << sig << " left " << (entries(dir).empty() ? "" : entries(dir)[0]);
  }
}

}  // namespace
