#pragma once
// Outputs that appear all together or not at all: each file is written under
// a temporary name in its folder and renamed when every one is complete; a
// StagedFiles destroyed before commit() removes its temporaries, so a failure
// half-way leaves the folder as it was.
#include <filesystem>
#include <string>
#include <vector>

namespace imb::campaign {

class StagedFiles {
 public:
  explicit StagedFiles(std::filesystem::path dir) : dir_(std::move(dir)) {}
  StagedFiles(const StagedFiles&) = delete;
  StagedFiles& operator=(const StagedFiles&) = delete;
  ~StagedFiles();

  // Writes `content` to the temporary of `name` (a plain file name in the folder).
  void write(const std::string& name, const std::string& content);
  // Takes over the temporary another program writes (see temporary_name);
  // register it before running the program, so a failure removes it too.
  void adopt(const std::string& name);
  // The temporary name `name` is staged under, relative to the folder.
  static std::string temporary_name(const std::string& name) { return "." + name + ".tmp"; }
  // Renames every staged file to its final name.
  void commit();

 private:
  std::filesystem::path dir_;
  std::vector<std::string> names_;
};

// Creates `dir` and proves a file can be written and renamed there; throws
// std::runtime_error naming the folder otherwise.
void check_folder_writable(const std::filesystem::path& dir);

}  // namespace imb::campaign
