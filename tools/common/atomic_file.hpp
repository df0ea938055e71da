#pragma once
// The one way a host command writes an output file: whole or not at all.
// Each file is written under a temporary name in its own folder (hidden, with
// the pid, so two processes never share one), flushed and closed with every
// error checked, and renamed into place only once it — or, for StagedFiles,
// every file of the set — is complete. A failure removes the temporaries, so
// it never leaves a half-written or mismatched output behind. Errors are
// std::runtime_error "cannot write PATH: reason", naming the target.
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

namespace imb {

// Writes `content` to `file` atomically (a StagedFiles of one file).
void write_file_atomically(const std::filesystem::path& file, std::string_view content);

// Files that appear all together or not at all. A StagedFiles destroyed
// before commit() removes its temporaries, so a failure half-way leaves every
// target as it was.
class StagedFiles {
 public:
  // Relative names are staged in `dir` (default: as given, i.e. the working folder).
  explicit StagedFiles(std::filesystem::path dir = {}) : dir_(std::move(dir)) {}
  StagedFiles(const StagedFiles&) = delete;
  StagedFiles& operator=(const StagedFiles&) = delete;
  ~StagedFiles();

  // Writes `content` to the temporary of `file`.
  void write(const std::filesystem::path& file, std::string_view content);
  // Takes over the temporary another program writes (see temporary_name);
  // register it before running the program, so a failure removes it too.
  void adopt(const std::filesystem::path& file);
  // Renames every staged file to its final name. A folder in a target's
  // place is refused before the first rename; a rename failing after an
  // earlier one succeeded is the one case that can leave a subset renamed
  // (each renamed file is still complete).
  void commit();

  // The temporary `file` is staged under, in the same folder ("dir/.name.tmp-PID"
  // for "dir/name"; relative when `file` is).
  static std::filesystem::path temporary_name(const std::filesystem::path& file);

 private:
  std::filesystem::path dir_;
  std::vector<std::filesystem::path> targets_;  // staged, not yet renamed
};

// Creates `dir` and proves a file can be written and renamed there; throws
// std::runtime_error naming the folder otherwise.
void check_folder_writable(const std::filesystem::path& dir);

}  // namespace imb
