#include "tools/experiments/slurm_backend.hpp"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <stdexcept>
#include <thread>

#include "tools/common/atomic_file.hpp"
#include "tools/common/run_program.hpp"

namespace imb {
namespace fs = std::filesystem;

namespace {

// sbatch expands %A, %a, %j... in --output; a literal '%' in the folder is "%%".
std::string escape_percent(const std::string& s) {
  std::string e;
  for (char c : s) e += c == '%' ? std::string("%%") : std::string(1, c);
  return e;
}

std::string trimmed(std::string s) {
  while (!s.empty() && (s.back() == '\n' || s.back() == '\r' || s.back() == ' ')) s.pop_back();
  return s;
}

// "123_4" → 4 when the job id is 123; -1 for anything else (e.g. "123_[5-7]" without -r).
int task_of(const std::string& squeue_id, const std::string& job_id) {
  const std::string prefix = job_id + "_";
  if (squeue_id.rfind(prefix, 0) != 0) return -1;
  const std::string rest = squeue_id.substr(prefix.size());
  if (rest.empty() || rest.find_first_not_of("0123456789") != std::string::npos) return -1;
  return std::stoi(rest);
}

std::string clock_text(double seconds) {
  const long s = static_cast<long>(seconds + 0.5);
  char buf[32];
  std::snprintf(buf, sizeof buf, "%ldm%02lds", s / 60, s % 60);
  return buf;
}

}  // namespace

std::string shell_single_quote(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

std::string array_spec(std::vector<int> tasks) {
  std::sort(tasks.begin(), tasks.end());
  tasks.erase(std::unique(tasks.begin(), tasks.end()), tasks.end());
  std::string spec;
  for (std::size_t i = 0; i < tasks.size();) {
    std::size_t j = i;
    while (j + 1 < tasks.size() && tasks[j + 1] == tasks[j] + 1) ++j;
    spec += (spec.empty() ? "" : ",") + std::to_string(tasks[i]);
    if (j > i) spec += "-" + std::to_string(tasks[j]);
    i = j + 1;
  }
  return spec;
}

std::string job_script_text(const SweepPlan& plan) {
  return "#!/bin/sh\n"
         "# imb sweep: Slurm array task i trains runs[i] of sweep.json in the folder below\n"
         "# (docs/sweep.md). Resources are on the sbatch command line, not here.\n"
         "exec " + shell_single_quote(plan.imb_exe.string()) + " sweep-task " + shell_single_quote(plan.out.string()) +
         " \"$SLURM_ARRAY_TASK_ID\"\n";
}

std::vector<std::string> sbatch_argv(const SweepPlan& plan, const std::vector<int>& tasks, const SweepOptions& o,
                                     const fs::path& script) {
  std::vector<std::string> a{"sbatch", "--parsable", "--job-name=imb-sweep", "--array=" + array_spec(tasks),
                             "--chdir=" + plan.out.string(),
                             "--output=" + escape_percent((plan.out / ".slurm").string()) + "/%A_%a.out",
                             "--cpus-per-task=" + std::to_string(o.cpus_per_task), "--requeue"};
  if (!o.time.empty()) a.push_back("--time=" + o.time);
  if (!o.partition.empty()) a.push_back("--partition=" + o.partition);
  if (!o.mem.empty()) a.push_back("--mem=" + o.mem);
  a.push_back(script.string());
  return a;
}

std::string submit_sweep(SweepPlan& plan, const std::vector<int>& tasks, const SweepOptions& o) {
  if (tasks.empty()) throw std::runtime_error("no task to submit");
  const fs::path dir = plan.out / ".slurm";
  fs::create_directories(dir);
  const fs::path script = dir / "sweep.sbatch";
  write_file_atomically(script, job_script_text(plan));
  fs::permissions(script, fs::perms::owner_exec, fs::perm_options::add);
  // sbatch's own error message reaches the user's stderr directly.
  const ProgramRun r = run_program(sbatch_argv(plan, tasks, o, script), {}, /*capture_output=*/true);
  if (!r.started) throw std::runtime_error("cannot run sbatch (is Slurm installed and on PATH?)");
  const std::string out = trimmed(r.output);
  const std::string job = out.substr(0, out.find(';'));  // --parsable: "id" or "id;cluster"
  if (!r.succeeded() || job.empty() || job.find_first_not_of("0123456789") != std::string::npos)
    throw std::runtime_error("sbatch failed (exit status " + std::to_string(r.exit_status) + ")" +
                             (out.empty() ? "" : ": " + out));
  plan.slurm_jobs.push_back({job, tasks});
  write_manifest(plan);
  return job;
}

std::map<int, std::string> active_slurm_tasks(const std::vector<std::string>& job_ids) {
  // Every listed job, filtered here: `squeue -j` fails on a job Slurm has already forgotten.
  const ProgramRun r = run_program({"squeue", "-h", "-r", "-o", "%i|%T"}, {}, /*capture_output=*/true);
  if (!r.started) throw std::runtime_error("cannot run squeue (is Slurm installed and on PATH?)");
  if (!r.succeeded()) throw std::runtime_error("squeue failed (exit status " + std::to_string(r.exit_status) + ")");
  std::map<int, std::string> active;
  std::size_t start = 0;
  while (start < r.output.size()) {
    const std::size_t end = std::min(r.output.find('\n', start), r.output.size());
    const std::string line = r.output.substr(start, end - start);
    start = end + 1;
    const std::size_t bar = line.find('|');
    if (bar == std::string::npos) continue;
    for (const std::string& job : job_ids) {
      const int task = task_of(line.substr(0, bar), job);
      if (task >= 0) active[task] = line.substr(bar + 1);
    }
  }
  return active;
}

std::vector<RunStatus> slurm_status(const SweepPlan& plan) {
  std::vector<std::string> jobs;
  for (const SlurmSubmission& s : plan.slurm_jobs) jobs.push_back(s.job_id);
  std::vector<RunStatus> status = status_from_files(plan);
  if (jobs.empty()) return status;
  const std::map<int, std::string> active = active_slurm_tasks(jobs);
  for (RunStatus& s : status) {
    const auto it = active.find(s.run.task);
    if (it == active.end() || s.state == RunState::done) continue;
    s.state = it->second == "PENDING" ? RunState::pending : RunState::running;
    s.detail = "Slurm: " + it->second;
  }
  return status;
}

void wait_for_slurm_job(const SweepPlan& plan, const std::string& job_id, const std::vector<int>& tasks,
                        double poll_seconds) {
  const auto start = std::chrono::steady_clock::now();
  std::string last_line;
  double last_print = -1e9;
  for (;;) {
    const std::map<int, std::string> active = active_slurm_tasks({job_id});
    int done = 0, running = 0, pending = 0, failed = 0;
    const std::vector<RunStatus> files = status_from_files(plan);
    for (int t : tasks) {
      const auto it = active.find(t);
      const RunState s = files[static_cast<std::size_t>(t)].state;
      if (s == RunState::done) ++done;
      else if (it != active.end()) ++(it->second == "PENDING" ? pending : running);
      else if (s == RunState::failed) ++failed;
    }
    const double t = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    char line[200];
    std::snprintf(line, sizeof line, "imb sweep: slurm job %s: %d/%zu done, %d running, %d pending, %d failed",
                  job_id.c_str(), done, tasks.size(), running, pending, failed);
    if (line != last_line || t - last_print >= 30) {
      std::fprintf(stderr, "%s, elapsed %s\n", line, clock_text(t).c_str());
      last_line = line;
      last_print = t;
    }
    if (active.empty()) return;
    std::this_thread::sleep_for(std::chrono::duration<double>(poll_seconds));
  }
}

}  // namespace imb
