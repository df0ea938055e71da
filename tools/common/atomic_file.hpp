#pragma once
// The output policy of every host command (docs/cli.md, "Output policy"):
// an output file appears whole or not at all, only ever as a regular file,
// and never in place of something else.
//
// Each file is written under a temporary name in its own folder (hidden, with
// the pid, so two processes never share one), flushed, fsync'ed and closed
// with every error checked, and renamed into place only once it — or, for
// StagedFiles, every file of the set — is complete; the folder is fsync'ed
// after the rename. A failure removes the temporaries (a signal too, see
// cleanup_on_signal.hpp; a temporary whose process died is removed by the
// next writer into its folder), so it never leaves a half-written or
// mismatched output behind. A target that exists as anything but a regular
// file (directory, device node, FIFO, socket, symbolic link), or that is a
// file the command read (note_input), is refused before anything is written.
// Errors are std::runtime_error "cannot write PATH: reason", naming the target.
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace imb {

// Who may read an output: everyone the umask lets (results), or its owner
// only (a private key: created 0600, so never world-readable, not even
// for an instant, whatever the umask).
enum class FileAccess { shared, owner_only };

// Writes `content` to `file` atomically (a StagedFiles of one file).
void write_file_atomically(const std::filesystem::path& file, std::string_view content,
                           FileAccess access = FileAccess::shared);

// Files that appear all together or not at all. A StagedFiles destroyed
// before commit() removes its temporaries (and the folder, if it created it),
// so a failure half-way leaves every target as it was.
class StagedFiles {
 public:
  // Relative names are staged in `dir` (default: as given, i.e. the working
  // folder); a `dir` that does not exist is created at the first write.
  explicit StagedFiles(std::filesystem::path dir = {}) : dir_(std::move(dir)) {}
  StagedFiles(const StagedFiles&) = delete;
  StagedFiles& operator=(const StagedFiles&) = delete;
  ~StagedFiles();

  // Writes `content` to the temporary of `file`.
  void write(const std::filesystem::path& file, std::string_view content, FileAccess access = FileAccess::shared);
  // Takes over the temporary another program writes (see temporary_name);
  // register it before running the program, so a failure removes it too.
  void adopt(const std::filesystem::path& file);
  // Renames every staged file to its final name. Every target is checked
  // (check_output_target) before the first rename; a rename failing after an
  // earlier one succeeded is the one case that can leave a subset renamed
  // (each renamed file is still complete).
  void commit();

  // The temporary `file` is staged under, in the same folder ("dir/.name.tmp-PID"
  // for "dir/name"; relative when `file` is).
  static std::filesystem::path temporary_name(const std::filesystem::path& file);

 private:
  struct Staged {
    std::filesystem::path target;
    int cleanup_slot;  // cleanup_on_signal's slot of its temporary
    bool adopted;      // written by another program: fsync'ed at commit
  };
  std::filesystem::path stage(const std::filesystem::path& file, bool adopted);

  std::filesystem::path dir_;
  std::vector<std::filesystem::path> created_folders_;  // by this set, deepest first
  std::vector<Staged> staged_;                          // not yet renamed
  bool committed_ = false;
};

// Proves a file can be written and renamed in `dir` and leaves the file
// system as it was: folders it had to create for the probe are removed
// again, so a command that fails later (a refused input) leaves no empty
// output folder. Throws std::runtime_error naming the folder otherwise.
void check_folder_writable(const std::filesystem::path& dir);

// Records a file the command read, so no output of the same process replaces
// it (input_registry.hpp). The input policy's readers (input_file.hpp) record
// every file they open; this is for a file read some other way.
void note_input(const std::filesystem::path& file);

// Throws "cannot write TARGET: …" when `target` exists as anything but a
// regular file, or is a file note_input recorded. Called for every target by
// StagedFiles; a command may call it early to refuse before long work.
void check_output_target(const std::filesystem::path& target);

// Flushes and closes standard output (std::cout and stdout); returns
// "cannot write standard output: REASON" if any write to it failed (a full
// disk, /dev/full, a closed pipe with SIGPIPE ignored). imb's main() calls it
// last, so no command reports success for an output it lost.
std::optional<std::string> close_standard_output();

// Creates the missing levels of `dir` (an output folder); returns them,
// deepest first, for remove_folders_if_empty. Throws "cannot create output
// folder DIR: reason", having removed what it created.
std::vector<std::filesystem::path> create_output_folders(const std::filesystem::path& dir);
// rmdir of each, in order: a folder someone else filled meanwhile stays.
void remove_folders_if_empty(const std::vector<std::filesystem::path>& folders);

}  // namespace imb
