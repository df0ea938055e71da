#pragma once
// The plan of one sweep folder and the life of one run in it, shared by the
// local and the Slurm backend of `imb sweep` (docs/sweep.md):
//   OUT/sweep.json                 the manifest: settings and runs; task i = runs[i]
//   OUT/.partial-<run>-<attempt>/  where an attempt trains; renamed to OUT/<run>
//                                  only after `imb train` exited 0 (FAILED inside if not)
//   OUT/<run>/                     a finished run folder, never half-written
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "tools/experiments/report_commands.hpp"

namespace imb {

struct SweepRunSpec {
  int task = 0;  // index in the manifest, = Slurm array task id
  std::string variant;
  int seed = 0;
  std::string name() const { return variant + "-s" + std::to_string(seed); }
};

struct SlurmSubmission {
  std::string job_id;
  std::vector<int> tasks;
};

struct SweepPlan {
  std::filesystem::path out;      // absolute
  std::filesystem::path imb_exe;  // the binary every run uses
  int episodes = 0;
  std::string config_file;        // absolute, or empty
  std::vector<std::string> sets;
  std::vector<SweepRunSpec> runs;
  std::vector<SlurmSubmission> slurm_jobs;
};

inline constexpr const char* kManifestName = "sweep.json";

// Builds the plan for `options`, merged with OUT/sweep.json when that exists
// (cli::UsageError when a seed or a variant is given twice):
// its runs keep their task ids, new ones are appended. Throws when the existing
// manifest has other episodes, config or --set values (the runs would mix).
SweepPlan plan_sweep(const SweepOptions& options, const std::filesystem::path& imb_exe);
// The runs of `plan` that `options` asks for, in seed-major order.
std::vector<SweepRunSpec> requested_runs(const SweepPlan& plan, const SweepOptions& options);

void write_manifest(const SweepPlan& plan);  // temp file + rename
// Throws std::runtime_error naming the file when it is missing or malformed.
SweepPlan read_manifest(const std::filesystem::path& out);

std::filesystem::path run_dir(const SweepPlan& plan, const SweepRunSpec& run);
// A finished run: OUT/<run> passes finished_run_problem (run_folder.hpp).
bool run_is_done(const SweepPlan& plan, const SweepRunSpec& run);

// Removes every stale .partial-<run>-* of `run`, creates a fresh one for
// `attempt` (e.g. "local1234", "slurm5678") and returns it.
std::filesystem::path begin_attempt(const SweepPlan& plan, const SweepRunSpec& run, const std::string& attempt);
// The `imb train` command line of one attempt.
std::vector<std::string> train_argv(const SweepPlan& plan, const SweepRunSpec& run,
                                    const std::filesystem::path& partial);
// After `imb train` exited with `wait_status`: on success moves `partial` into
// place as OUT/<run> (replacing an older one) and returns nullopt; otherwise
// writes partial/FAILED and returns the failure message.
std::optional<std::string> finish_attempt(const SweepPlan& plan, const SweepRunSpec& run,
                                          const std::filesystem::path& partial, int wait_status);

// `imb sweep-task OUT TASK`: one attempt of runs[TASK] (the body of a Slurm array
// task). Returns the exit code: 0 when the run folder is in place.
int run_sweep_task(const std::filesystem::path& out, int task, const std::string& attempt);

enum class RunState { done, running, pending, failed, interrupted, not_started };
const char* to_string(RunState s);

struct RunStatus {
  SweepRunSpec run;
  RunState state = RunState::not_started;
  std::string detail;  // failure message, or the attempt folder
};
// From the folder alone: done, failed, running (an attempt of a live process
// on this host), interrupted (an attempt nobody runs) or not started. The Slurm
// backend refines running/pending/interrupted with squeue.
std::vector<RunStatus> status_from_files(const SweepPlan& plan);

}  // namespace imb
