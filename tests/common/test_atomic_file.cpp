// tools/common/atomic_file.hpp: every output appears complete, or none changes.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "tools/common/atomic_file.hpp"

namespace {

namespace fs = std::filesystem;

fs::path fresh_dir(const std::string& name) {
  const fs::path dir = fs::path(IMB_TEST_TMP_DIR) / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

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

TEST(CheckFolderWritable, CreatesTheFolderAndLeavesItEmpty) {
  const fs::path dir = fresh_dir("WritableOk") / "new" / "out";
  imb::check_folder_writable(dir);
  EXPECT_TRUE(fs::is_directory(dir));
  EXPECT_TRUE(entries(dir).empty());
}

TEST(CheckFolderWritable, AFolderUnderARegularFileIsRefusedByName) {
  const fs::path dir = fresh_dir("WritableRefused");
  std::ofstream(dir / "file") << "x";
  const std::string what = error_of([&] { imb::check_folder_writable(dir / "file" / "out"); });
  EXPECT_NE(what.find((dir / "file" / "out").string()), std::string::npos) << what;
}

}  // namespace
