// `imb sweep`: variants × seeds of `imb train`, either as child processes of
// this same binary, at most J at once (local), or as one Slurm job array
// (slurm); then `imb report` on the output folder. Both backends run each
// attempt the same way (sweep_plan.hpp): train into OUT/.partial-<run>-<attempt>,
// rename to OUT/<run> when `imb train` succeeded.
#include <sched.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <csignal>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <map>
#include <stdexcept>
#include <thread>

#include "tools/common/cli_error.hpp"
#include "tools/common/folder_lock.hpp"
#include "tools/common/number_option.hpp"
#include "tools/experiments/report_commands.hpp"
#include "tools/plants/plant_option.hpp"
#include "tools/experiments/slurm_backend.hpp"
#include "tools/experiments/sweep_plan.hpp"
#include "tools/common/run_program.hpp"
#include "tools/blob/plant_check.hpp"
#include "tools/train/config_request.hpp"
#include "tools/train/train_config.hpp"

namespace imb {
namespace fs = std::filesystem;

namespace {

std::string clock_text(double seconds) {
  const long s = static_cast<long>(seconds + 0.5);
  char buf[32];
  if (s >= 3600) std::snprintf(buf, sizeof buf, "%ldh%02ldm%02lds", s / 3600, s / 60 % 60, s % 60);
  else std::snprintf(buf, sizeof buf, "%ldm%02lds", s / 60, s % 60);
  return buf;
}

// Like nproc: the cores this process may run on, which honours taskset/cgroups.
int usable_cores() {
  cpu_set_t set;
  if (sched_getaffinity(0, sizeof set, &set) == 0) return std::max(1, CPU_COUNT(&set));
  return std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
}

struct LocalAttempt {
  SweepRunSpec run;
  fs::path partial;
};

volatile std::sig_atomic_t g_stop_signal = 0;
extern "C" void note_stop_signal(int sig) { g_stop_signal = sig; }

// While the local runs train: SIGINT, SIGTERM and SIGHUP are noted, and the
// loop forwards them to the children (each in its own process group) and
// waits for them. SIGKILL cannot be caught: the children then die by
// PR_SET_PDEATHSIG (spawn_logged).
class StopSignals {
 public:
  StopSignals() {
    g_stop_signal = 0;
    struct sigaction sa {};
    sa.sa_handler = note_stop_signal;
    sigemptyset(&sa.sa_mask);
    for (std::size_t i = 0; i < kSignals.size(); ++i) sigaction(kSignals[i], &sa, &old_[i]);
  }
  ~StopSignals() {
    for (std::size_t i = 0; i < kSignals.size(); ++i) sigaction(kSignals[i], &old_[i], nullptr);
  }
  StopSignals(const StopSignals&) = delete;
  StopSignals& operator=(const StopSignals&) = delete;

 private:
  static constexpr std::array<int, 3> kSignals{SIGINT, SIGTERM, SIGHUP};
  std::array<struct sigaction, 3> old_{};
};

// Forwards `sig` to every running attempt and waits for them; their attempt
// folders stay as they are, so --status calls them interrupted.
[[noreturn]] void stop_children(const std::map<pid_t, LocalAttempt>& running, int sig) {
  for (const auto& [pid, attempt] : running) kill(-pid, sig);
  for (const auto& [pid, attempt] : running) wait_for(pid);
  throw std::runtime_error("interrupted by signal " + std::to_string(sig) + " (" + strsignal(sig) + "): stopped " +
                           std::to_string(running.size()) + " running runs; --resume runs them again");
}

// Runs `pending` at most `jobs` at once; returns the failure messages.
std::vector<std::string> run_local(const SweepPlan& plan, const std::vector<SweepRunSpec>& pending, int jobs) {
  const StopSignals stop_signals;
  const std::size_t total = pending.size();
  const auto start = std::chrono::steady_clock::now();
  auto elapsed = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(); };
  std::map<pid_t, LocalAttempt> running;
  std::vector<std::string> failures;
  std::size_t next = 0, done = 0;
  double last_progress = 0;
  auto progress = [&](const char* event, const SweepRunSpec* r) {
    const double t = elapsed();
    std::string eta = "?";
    if (done > 0 && done < total) eta = clock_text(t / static_cast<double>(done) * static_cast<double>(total - done));
    else if (done == total) eta = "0m00s";
    std::fprintf(stderr, "imb sweep: %zu/%zu done, %zu running, elapsed %s, ETA %s%s%s%s\n", done, total,
                 running.size(), clock_text(t).c_str(), eta.c_str(), r ? " — " : "", r ? r->name().c_str() : "",
                 event);
    last_progress = t;
  };
  const std::string attempt = "local" + std::to_string(::getpid());
  auto fill = [&] {
    while (next < total && static_cast<int>(running.size()) < jobs) {
      const SweepRunSpec& r = pending[next++];
      const fs::path partial = begin_attempt(plan, r, attempt);
      running.emplace(spawn_logged(train_argv(plan, r, partial), partial / "train.log"), LocalAttempt{r, partial});
    }
  };
  while (next < total || !running.empty()) {
    if (g_stop_signal != 0) stop_children(running, g_stop_signal);
    fill();
    int status = 0;
    const pid_t pid = waitpid(-1, &status, WNOHANG);
    if (pid > 0 && running.count(pid)) {
      const LocalAttempt a = running.at(pid);
      running.erase(pid);
      ++done;
      const auto failure = finish_attempt(plan, a.run, a.partial, status);
      fill();  // start the next run before reporting, so "running" is current
      if (failure) failures.push_back(*failure);
      progress(failure ? " FAILED" : " finished", &a.run);
      continue;
    }
    if (pid < 0 && errno != EINTR) throw std::runtime_error(std::string("waitpid: ") + std::strerror(errno));
    if (elapsed() - last_progress >= 30) progress("", nullptr);
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  return failures;
}

// Submits `pending` as one array; with --wait, returns the failures once Slurm is done with it.
std::vector<std::string> run_slurm(SweepPlan& plan, const std::vector<SweepRunSpec>& pending, const SweepOptions& o,
                                   bool& finished) {
  std::vector<int> tasks;
  for (const SweepRunSpec& r : pending) tasks.push_back(r.task);
  const std::string job = submit_sweep(plan, tasks, o);
  std::fprintf(stderr, "imb sweep: submitted Slurm job %s (array %s); logs in %s\n", job.c_str(),
               array_spec(tasks).c_str(), (plan.out / ".slurm").c_str());
  std::printf("%s\n", job.c_str());
  std::fflush(stdout);
  finished = o.wait;
  if (!o.wait) return {};
  wait_for_slurm_job(plan, job, tasks, o.poll_seconds);
  std::vector<std::string> failures;
  const std::vector<RunStatus> status = status_from_files(plan);
  for (int t : tasks) {
    const RunStatus& s = status[static_cast<std::size_t>(t)];
    if (s.state == RunState::done) continue;
    failures.push_back(s.state == RunState::failed
                           ? s.detail
                           : s.run.name() + " " + to_string(s.state) + " after the job ended; see " +
                                 (plan.out / ".slurm").string() + "/" + job + "_" + std::to_string(t) + ".out");
  }
  return failures;
}

}  // namespace

namespace {

// The checks `imb train --config FILE` makes, once: a missing or bad file is
// one error naming it, not one failed run per variant and seed.
void check_config_file(const std::string& path) {
  cli::naming_file(path, [&] {
    train::TrainConfig cfg;
    train::load_config_file(cfg, path);
    train::validate_config(cfg);
  });
}

}  // namespace

int run_sweep(const SweepOptions& o, const fs::path& imb_exe) {
  if (o.backend != "local" && o.backend != "slurm")
    throw cli::UsageError("--backend must be local or slurm, got " + quoted_text(o.backend));
  if (!o.config_file.empty()) check_config_file(o.config_file);
  const FolderLock lock(o.out);  // one sweep per folder, from reading its manifest to the report
  SweepPlan plan = plan_sweep(o, imb_exe);
  std::vector<SweepRunSpec> pending;
  int skipped = 0;
  // Seed-major order: an early look at a half-finished sweep already compares every variant.
  for (const SweepRunSpec& r : requested_runs(plan, o)) {
    if (o.resume && run_is_done(plan, r)) { ++skipped; continue; }
    pending.push_back(r);
  }
  write_manifest(plan);
  const int jobs = o.jobs > 0 ? o.jobs : usable_cores();
  const std::size_t total = pending.size();
  std::fprintf(stderr, "imb sweep: %zu runs (%zu variants × %zu seeds, %d skipped as done), %s -> %s\n", total,
               o.variants.size(), o.seeds.size(), skipped,
               o.backend == "local" ? (std::to_string(jobs) + " at once").c_str() : "on Slurm", plan.out.c_str());

  std::vector<std::string> failures;
  bool finished = true;
  if (total > 0 && o.backend == "slurm") failures = run_slurm(plan, pending, o, finished);
  else if (total > 0) failures = run_local(plan, pending, jobs);
  for (const std::string& f : failures) std::fprintf(stderr, "imb sweep: error: run %s\n", f.c_str());
  if (finished && o.report && failures.size() < total + static_cast<std::size_t>(skipped)) {
    ReportOptions report;
    report.dirs = {plan.out};
    report.command = current_command_line();
    report.caller_holds_lock = true;
    write_report(report);
  }
  return failures.empty() ? 0 : 1;
}

int print_sweep_status(const fs::path& dir) {
  const SweepPlan plan = read_manifest(dir);
  const std::vector<RunStatus> status = plan.slurm_jobs.empty() ? status_from_files(plan) : slurm_status(plan);
  std::map<RunState, int> counts;
  for (const RunStatus& s : status) ++counts[s.state];
  std::printf("%s: %zu runs: %d done, %d running, %d pending, %d failed, %d interrupted, %d not started\n",
              plan.out.c_str(), status.size(), counts[RunState::done], counts[RunState::running],
              counts[RunState::pending], counts[RunState::failed], counts[RunState::interrupted],
              counts[RunState::not_started]);
  for (const RunStatus& s : status)
    std::printf("  task %-3d %-20s %-11s %s\n", s.run.task, s.run.name().c_str(), to_string(s.state),
                s.detail.c_str());
  return counts[RunState::failed] + counts[RunState::interrupted] > 0 ? 1 : 0;
}

namespace {

fs::path this_executable() {
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (ec) throw std::runtime_error("cannot find this executable: " + ec.message());
  return exe;
}

// The attempt tag of a Slurm array task: its own job id (the same on a requeue,
// whose stale partial folder begin_attempt then removes).
std::string slurm_attempt_tag() {
  const char* job = std::getenv("SLURM_JOB_ID");
  return job && *job ? std::string("slurm") + job : "task" + std::to_string(::getpid());
}

// An existing sweep folder's runs are for its plant (sweep.json's config and
// --set values): --plant names the plant it must be for (refused naming the
// file and both plants, exit 1); without it, the sweep goes on with the
// folder's plant, as `--plant` recorded it.
void continue_sweeps_plant(SweepOptions& o, std::string& plant) {
  const fs::path manifest = o.out / kManifestName;
  if (!fs::exists(manifest)) return;
  const SweepPlan old = read_manifest(o.out);
  train::ConfigRequest request;  // what every run of the folder resolves
  request.config_file = old.config_file;
  request.sets = old.sets;
  const std::string theirs =
      cli::naming_file(manifest.string(), [&] { return train::resolve_request(request); }).config().plant.id;
  input_plant("sweep", theirs, 0, manifest.string(), plant);
  const std::string recorded = "plant.id=" + theirs;
  if (plant.empty() && !old.sets.empty() && old.sets.front() == recorded &&
      (o.sets.empty() || o.sets.front() != recorded))
    plant = theirs;
}

void register_sweep_task_command(CLI::App& app, int& exit_code) {
  auto dir = std::make_shared<fs::path>();
  auto task = std::make_shared<int>(-1);
  CLI::App* cmd = app.add_subcommand("sweep-task", "One run of a sweep folder (the body of a Slurm array task)");
  cmd->group("");  // internal: not listed in --help
  cmd->add_option("dir", *dir, "Sweep folder (holds sweep.json)")->required();
  cli::add_number_option(*cmd, "task", *task, "Task id = index in sweep.json's runs", 0)->required();
  cli::report_into(*cmd, "sweep-task", exit_code,
                   [dir, task] { return run_sweep_task(*dir, *task, slurm_attempt_tag()); });
}

}  // namespace

void register_sweep_command(CLI::App& app, int& exit_code) {
  auto o = std::make_shared<SweepOptions>();
  auto status_dir = std::make_shared<fs::path>();
  auto plant = std::make_shared<std::string>();
  CLI::App* cmd = app.add_subcommand("sweep", "Run imb train for variants × seeds in parallel or on Slurm, then imb report");
  cmd->add_option("--variants", o->variants, "Comma-separated variants")->delimiter(',')->capture_default_str();
  cli::add_number_list_option(*cmd, "--seeds", o->seeds, "Comma-separated seeds", 0, train::kMaxSeed, ',')
      ->capture_default_str();
  cli::add_number_option(*cmd, "--episodes", o->episodes, "Real episodes per run", 1)->capture_default_str();
  cmd->add_option("--out", o->out, "Output folder; runs go to OUT/<variant>-s<seed>")->capture_default_str();
  cli::add_number_option(*cmd, "--jobs,-j", o->jobs, "Local backend: runs at once (default: number of cores)", 1);
  cmd->add_option("--config", o->config_file, "Config file passed to every run");
  plants::add_plant_option(*cmd, *plant)->description("Plant of every run (passed on as --set plant.id=NAME): " +
                                                     plants::plant_id_list() + " (default " +
                                                     plants::default_plant_id() + ")");
  cmd->add_option("--set", o->sets, "Override a config key in every run: --set key=value (repeatable)");
  cmd->add_flag("--resume", o->resume, "Skip runs whose run folder is complete");
  // Reporting is on by default; one flag turns it off (a "--report,!--no-report"
  // pair made CLI11 print "--no-report{false}" next to "(default on)").
  cmd->add_flag_callback("--no-report", [o] { o->report = false; }, "Skip the imb report on OUT at the end");
  cmd->add_option("--backend", o->backend, "Backend: local (child processes) or slurm (one job array)")->capture_default_str();
  cli::add_number_option(*cmd, "--cpus-per-task", o->cpus_per_task, "Slurm: CPUs of each array task", 1)
      ->capture_default_str();
  cmd->add_option("--time", o->time, "Slurm: time limit of each task (sbatch --time)");
  cmd->add_option("--partition", o->partition, "Slurm: partition (sbatch --partition)");
  cmd->add_option("--mem", o->mem, "Slurm: memory of each task (sbatch --mem)");
  cmd->add_flag("--wait", o->wait, "Slurm: wait for the job, with progress, then report (default: print the job id)");
  cli::add_number_option(*cmd, "--poll", o->poll_seconds, "Slurm --wait: seconds between squeue polls", 0.1, 3600.0)
      ->capture_default_str();
  cmd->add_option("--status", *status_dir, "Print the state of every run of sweep folder DIR and exit");
  cli::report_into(*cmd, "sweep", exit_code, [o, status_dir, plant] {
    check_requested_plant(*plant);
    if (status_dir->empty()) continue_sweeps_plant(*o, *plant);
    if (!plant->empty()) o->sets.insert(o->sets.begin(), "plant.id=" + *plant);
    return status_dir->empty() ? run_sweep(*o, this_executable()) : print_sweep_status(*status_dir);
  });
  register_sweep_task_command(app, exit_code);
}

}  // namespace imb
