// write_files_atomically: all outputs appear complete, or none changes.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "blob_test_util.hpp"
#include "tools/blob/blob_codec.hpp"

namespace {

namespace fs = std::filesystem;

std::span<const std::uint8_t> bytes_of(const std::string& s) {
  return {reinterpret_cast<const std::uint8_t*>(s.data()), s.size()};
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p);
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

TEST(AtomicWrite, WritesEveryFileAndLeavesNoTemporaries) {
  const fs::path dir = blobtest::temp_dir("AtomicWriteOk");
  const std::string a = "alpha", b = "beta";
  imb::write_files_atomically({{(dir / "a.c").string(), bytes_of(a)}, {(dir / "a.h").string(), bytes_of(b)}});
  EXPECT_EQ(slurp(dir / "a.c"), a);
  EXPECT_EQ(slurp(dir / "a.h"), b);
  EXPECT_EQ(entries(dir), (std::vector<std::string>{"a.c", "a.h"}));
}

TEST(AtomicWrite, AFailingSecondFileLeavesTheFirstUntouched) {
  const fs::path dir = blobtest::temp_dir("AtomicWriteFail");
  std::ofstream(dir / "a.c") << "old source";
  const std::string a = "new source", b = "new header";
  // The header cannot be written (its folder does not exist).
  EXPECT_THROW(imb::write_files_atomically(
                   {{(dir / "a.c").string(), bytes_of(a)}, {(dir / "missing" / "a.h").string(), bytes_of(b)}}),
               std::runtime_error);
  EXPECT_EQ(slurp(dir / "a.c"), "old source");
  EXPECT_EQ(entries(dir), std::vector<std::string>{"a.c"});
}

TEST(AtomicWrite, ADirectoryInATargetsPlaceIsRefusedBeforeAnyRename) {
  const fs::path dir = blobtest::temp_dir("AtomicWriteDir");
  fs::create_directory(dir / "a.h");
  const std::string a = "source", b = "header";
  EXPECT_THROW(imb::write_files_atomically({{(dir / "a.c").string(), bytes_of(a)}, {(dir / "a.h").string(), bytes_of(b)}}),
               std::runtime_error);
  EXPECT_FALSE(fs::exists(dir / "a.c"));
  EXPECT_EQ(entries(dir), std::vector<std::string>{"a.h"});
}

}  // namespace
