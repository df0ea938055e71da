#pragma once
// The one error convention of every `imb` command (docs/cli.md):
//   0  success
//   1  the work failed: a missing, unreadable or refused input file, an
//      output that cannot be written, a run that failed
//   2  usage error: the command line alone is wrong (unknown flag or
//      subcommand, a value its option refuses, a required argument missing)
// Every error is one line on stderr, "imb <command>: error: <what>", and an
// error that concerns a file names the file.
#include <cstdio>
#include <exception>
#include <functional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>

#include "tools/common/quoted_text.hpp"

namespace imb::cli {

inline constexpr int kExitSuccess = 0;
inline constexpr int kExitFailure = 1;
inline constexpr int kExitUsage = 2;

// A command-line value the parser accepted but the command refuses
// (e.g. `--set` without '='): reported with exit code 2.
struct UsageError : std::invalid_argument {
  using std::invalid_argument::invalid_argument;
};

// The line is escaped as a whole (tools/common/quoted_text.hpp): a value
// from the user or a file cannot reach the terminal raw, nor add a line.
inline void print_error(std::string_view command, std::string_view what) {
  const std::string line = escaped(command) + (command.empty() ? "" : ": ") + "error: " + escaped(what);
  std::fprintf(stderr, "imb%s%s\n", command.empty() ? ": " : " ", line.c_str());
}

// Runs a command body and returns its exit code; an escaped exception is
// printed and becomes 2 (UsageError) or 1 (anything else).
inline int run_reported(std::string_view command, const std::function<int()>& body) {
  try {
    return body();
  } catch (const UsageError& e) {
    print_error(command, e.what());
    return kExitUsage;
  } catch (const std::exception& e) {
    print_error(command, e.what());
    return kExitFailure;
  }
}

// Makes `body` the callback of subcommand `cmd` (a CLI::App): it runs under
// run_reported as `command`, and its result becomes the process's exit code.
template <class App, class Body>
void report_into(App& cmd, std::string command, int& exit_code, Body body) {
  cmd.callback([command = std::move(command), &exit_code, body = std::move(body)] {
    exit_code = run_reported(command, body);
  });
}

// An error about one file whose message names it (the input policy's
// refusals, tools/common/input_file.hpp): `file` says which, exactly.
struct FileError : std::runtime_error {
  FileError(std::string path, const std::string& what) : std::runtime_error(what), file(std::move(path)) {}
  std::string file;
};

// True when `what` starts by naming `path` as the project's readers do:
// "PATH: …", "PATH:LINE: …" or "PATH line N: …". A prefix, not a substring:
// a file named `a` is not named by "truncated: blob refused".
inline bool names_file_first(std::string_view what, std::string_view path) {
  if (path.empty() || !what.starts_with(path)) return false;
  const std::string_view rest = what.substr(path.size());
  return rest.starts_with(":") || rest.starts_with(" line ");
}

// Runs fn; an exception that does not name `path` yet (by FileError or by a
// leading "PATH:") comes out as "<path>: <message>", so a reader's
// "bad_magic" says which file.
template <class F>
decltype(auto) naming_file(const std::string& path, F&& fn) {
  try {
    return std::forward<F>(fn)();
  } catch (const UsageError&) {
    throw;
  } catch (const FileError& e) {
    if (e.file == path) throw;
    throw FileError(path, path + ": " + e.what());
  } catch (const std::exception& e) {
    if (names_file_first(e.what(), path)) throw;
    throw FileError(path, path + ": " + e.what());
  }
}

}  // namespace imb::cli
