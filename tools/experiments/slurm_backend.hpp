#pragma once
// The Slurm backend of `imb sweep`: one job array per submission, task i runs
// runs[i] of OUT/sweep.json through `imb sweep-task` (docs/sweep.md). sbatch and
// squeue run without a shell; the job script quotes every path it holds.
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "tools/experiments/sweep_plan.hpp"

namespace imb {

// Single-quotes `s` for a POSIX shell: safe for any byte string without NUL.
std::string shell_single_quote(const std::string& s);

// "0-3", "0,2,5-7": sorted task ids, runs of consecutive ids collapsed.
std::string array_spec(std::vector<int> tasks);

// The job script: exec the imb binary on OUT and $SLURM_ARRAY_TASK_ID.
std::string job_script_text(const SweepPlan& plan);

// The sbatch command line for `tasks`; resources come from options (empty ones are left to Slurm).
std::vector<std::string> sbatch_argv(const SweepPlan& plan, const std::vector<int>& tasks,
                                     const SweepOptions& options, const std::filesystem::path& script);

// Writes OUT/.slurm/sweep.sbatch, submits the array, records the job in the
// manifest and returns the job id. Throws with sbatch's message on failure.
std::string submit_sweep(SweepPlan& plan, const std::vector<int>& tasks, const SweepOptions& options);

// Task id → squeue state (PENDING, RUNNING, COMPLETING, ...) of every array
// task of `job_ids` that Slurm still lists.
std::map<int, std::string> active_slurm_tasks(const std::vector<std::string>& job_ids);

// Folder status refined by squeue: tasks Slurm lists as pending or running
// (a requeued task too) are so, whatever their folder says.
std::vector<RunStatus> slurm_status(const SweepPlan& plan);

// Polls until no task of `job_id` is queued or running, printing progress.
void wait_for_slurm_job(const SweepPlan& plan, const std::string& job_id, const std::vector<int>& tasks,
                        double poll_seconds);

}  // namespace imb
