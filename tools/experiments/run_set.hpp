#pragma once
// What `imb report` checks before merging run folders from anywhere (several
// sweep folders, machines, backends): that they come from one commit and one
// configuration, that no variant × seed appears twice, and which runs are
// missing or failed (docs/sweep.md).
#include <filesystem>
#include <map>
#include <ostream>
#include <string>
#include <vector>

#include "tools/experiments/run_folder.hpp"

namespace imb {

class RunSetError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct RunSetCheck {
  std::vector<std::string> missing;  // "imb seed 20: not started (in /runs/sweep/sweep.json)"
  std::vector<std::string> failed;   // "imb-s20 failed: exit code 1, see …/train.log"
  std::map<std::string, std::vector<std::string>> commits;  // commit → run folders
  std::vector<std::string> config_differences;              // empty: one configuration
};

// `args` are the report's arguments, `runs` the finished folders found in them,
// `unfinished` the folders find_run_folders skipped. Expected runs are those of
// every OUT/sweep.json among the arguments plus the full grid of the variants ×
// seeds seen (in the runs or the manifests). Throws RunSetError when a variant × seed repeats, or, unless
// `allow_mixed`, when the runs name more than one commit or configuration.
RunSetCheck check_run_set(const std::vector<std::filesystem::path>& args, const std::vector<RunFolder>& runs,
                          const std::vector<std::filesystem::path>& unfinished, bool allow_mixed);

// The check as lines on stderr, and as report.md's last section.
void print_run_set_check(const RunSetCheck& check);
void write_run_set_section(std::ostream& out, const RunSetCheck& check);

}  // namespace imb
