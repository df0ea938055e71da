#pragma once
// What an interrupted `imb` must not leave behind (docs/cli.md, "Output
// policy"): on SIGINT, SIGTERM, SIGHUP or SIGPIPE the handler kills the
// programs run_program waits for (gnuplot, …), removes the temporaries of
// StagedFiles, and then dies of the same signal. The handler only does
// async-signal-safe work (kill, waitpid, unlink) on fixed-size tables that
// registration fills; it is installed on the first registration, and only for
// a signal whose disposition is still the default (a signal the caller
// ignores, e.g. SIGINT of a background job, stays ignored). SIGKILL cannot be
// handled: its temporaries are removed by the next writer into the folder
// (atomic_file.cpp), and children die with imb by PR_SET_PDEATHSIG
// (run_program.cpp).
#include <sys/types.h>

#include <filesystem>

namespace imb::cleanup {

// Remembers `file` (made absolute) for removal on a signal; returns its slot,
// or -1 when the table is full (the file is then left to the stale sweep).
int track_temporary(const std::filesystem::path& file);
// Forgets a slot (renamed or removed by the caller); -1 is ignored.
void untrack_temporary(int slot);

// A child to SIGKILL and reap before the temporaries are removed, so it cannot
// write one again after the handler removed it.
void track_child(pid_t pid);
void untrack_child(pid_t pid);

// The handler's work without dying: for a command that installs a handler of
// its own for these signals (async-signal-safe).
void remove_everything_tracked() noexcept;

}  // namespace imb::cleanup
