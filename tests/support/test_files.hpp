#pragma once
// Files for tests: a file's whole content, and an empty scratch folder. A test
// target that defines IMB_TEST_TMP_DIR gets fresh_dir(name) under it.
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

namespace imb_test {
namespace fs = std::filesystem;

// The whole file, bytes as they are; empty when it cannot be read.
inline std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// `dir`, emptied (made when missing).
inline fs::path fresh_folder(const fs::path& dir) {
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

#ifdef IMB_TEST_TMP_DIR
// An empty folder IMB_TEST_TMP_DIR/name ("area/name" keeps one binary's folders apart).
inline fs::path fresh_dir(const std::string& name) { return fresh_folder(fs::path(IMB_TEST_TMP_DIR) / name); }
#endif

}  // namespace imb_test
