// `imb sweep`: variants × seeds of `imb train`, as child processes of this same
// binary, at most J at once; then `imb report` on the output folder.
#include <fcntl.h>
#include <sched.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <map>
#include <stdexcept>
#include <thread>

#include "tools/train/report_commands.hpp"

extern char** environ;

namespace imb {
namespace fs = std::filesystem;

namespace {

struct SweepRun {
  std::string variant;
  int seed = 0;
  fs::path dir;
  std::string name() const { return variant + "-s" + std::to_string(seed); }
};

std::vector<std::string> train_args(const SweepOptions& o, const SweepRun& r, const fs::path& exe) {
  std::vector<std::string> a{exe.string(), "train", "--variant", r.variant, "--seed", std::to_string(r.seed),
                             "--episodes", std::to_string(o.episodes), "--quiet", "--out", r.dir.string()};
  if (!o.config_file.empty()) a.insert(a.end(), {"--config", o.config_file});
  for (const std::string& s : o.sets) a.insert(a.end(), {"--set", s});
  return a;
}

// Starts one child with stdout and stderr going to DIR/train.log.
pid_t spawn_train(const std::vector<std::string>& args, const fs::path& log) {
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, STDERR_FILENO, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_adddup2(&actions, STDERR_FILENO, STDOUT_FILENO);
  posix_spawn_file_actions_addopen(&actions, STDIN_FILENO, "/dev/null", O_RDONLY, 0);
  std::vector<char*> argv;
  for (const std::string& s : args) argv.push_back(const_cast<char*>(s.c_str()));
  argv.push_back(nullptr);
  pid_t pid = 0;
  const int rc = posix_spawn(&pid, argv[0], &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (rc != 0) throw std::runtime_error("cannot start " + args[0] + ": " + std::strerror(rc));
  return pid;
}

std::string describe_status(int status) {
  if (WIFEXITED(status)) return "exit code " + std::to_string(WEXITSTATUS(status));
  if (WIFSIGNALED(status)) return std::string("killed by signal ") + strsignal(WTERMSIG(status));
  return "status " + std::to_string(status);
}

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

}  // namespace

int run_sweep(const SweepOptions& o, const fs::path& imb_exe) {
  if (o.variants.empty() || o.seeds.empty()) throw std::runtime_error("nothing to run: empty --variants or --seeds");
  if (o.episodes < 1) throw std::runtime_error("--episodes must be ≥ 1");
  const int jobs = o.jobs > 0 ? o.jobs : usable_cores();

  // Seed-major order: an early look at a half-finished sweep already compares every variant.
  std::vector<SweepRun> pending;
  int skipped = 0;
  for (int seed : o.seeds)
    for (const std::string& v : o.variants) {
      SweepRun r{v, seed, o.out / (v + "-s" + std::to_string(seed))};
      if (o.resume && fs::exists(r.dir / "summary.json")) { ++skipped; continue; }
      pending.push_back(std::move(r));
    }
  const std::size_t total = pending.size();
  std::fprintf(stderr, "imb sweep: %zu runs (%zu variants × %zu seeds, %d skipped as done), %d at once -> %s\n",
               total, o.variants.size(), o.seeds.size(), skipped, jobs, o.out.c_str());

  const auto start = std::chrono::steady_clock::now();
  auto elapsed = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(); };
  std::map<pid_t, SweepRun> running;
  std::vector<std::string> failures;
  std::size_t next = 0, done = 0;
  double last_progress = 0;
  auto progress = [&](const char* event, const SweepRun* r) {
    const double t = elapsed();
    std::string eta = "?";
    if (done > 0 && done < total) eta = clock_text(t / static_cast<double>(done) * static_cast<double>(total - done));
    else if (done == total) eta = "0m00s";
    std::fprintf(stderr, "imb sweep: %zu/%zu done, %zu running, elapsed %s, ETA %s%s%s%s\n", done, total,
                 running.size(), clock_text(t).c_str(), eta.c_str(), r ? " — " : "", r ? r->name().c_str() : "",
                 event);
    last_progress = t;
  };

  auto fill = [&] {
    while (next < total && static_cast<int>(running.size()) < jobs) {
      SweepRun& r = pending[next++];
      fs::create_directories(r.dir);
      const pid_t pid = spawn_train(train_args(o, r, imb_exe), r.dir / "train.log");
      running.emplace(pid, r);
    }
  };
  while (next < total || !running.empty()) {
    fill();
    int status = 0;
    const pid_t pid = waitpid(-1, &status, WNOHANG);
    if (pid > 0 && running.count(pid)) {
      const SweepRun r = running.at(pid);
      running.erase(pid);
      ++done;
      const bool ok = WIFEXITED(status) && WEXITSTATUS(status) == 0 && fs::exists(r.dir / "summary.json");
      fill();  // start the next run before reporting, so "running" is current
      if (!ok) {
        failures.push_back(r.name() + " failed: " + describe_status(status) + ", see " + (r.dir / "train.log").string());
        progress(" FAILED", &r);
      } else {
        progress(" finished", &r);
      }
      continue;
    }
    if (pid < 0 && errno != EINTR) throw std::runtime_error(std::string("waitpid: ") + std::strerror(errno));
    if (elapsed() - last_progress >= 30) progress("", nullptr);
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }

  int rc = 0;
  if (!failures.empty()) {
    for (const std::string& f : failures) std::fprintf(stderr, "imb sweep: error: run %s\n", f.c_str());
    rc = 1;
  }
  if (o.report && failures.size() < total + skipped) {
    ReportOptions report;
    report.dirs = {o.out};
    report.command = current_command_line();
    write_report(report);
  }
  return rc;
}

void register_sweep_command(CLI::App& app, int& exit_code) {
  auto o = std::make_shared<SweepOptions>();
  CLI::App* cmd = app.add_subcommand("sweep", "Run imb train for variants × seeds in parallel, then imb report");
  cmd->add_option("--variants", o->variants, "Comma-separated variants")->delimiter(',')->capture_default_str();
  cmd->add_option("--seeds", o->seeds, "Comma-separated seeds")->delimiter(',')->capture_default_str();
  cmd->add_option("--episodes", o->episodes, "Real episodes per run")->capture_default_str();
  cmd->add_option("--out", o->out, "Output folder; runs go to OUT/<variant>-s<seed>")->capture_default_str();
  cmd->add_option("--jobs,-j", o->jobs, "Runs at once (default: number of cores)");
  cmd->add_option("--config", o->config_file, "Config file passed to every run");
  cmd->add_option("--set", o->sets, "key=value override passed to every run (repeatable)");
  cmd->add_flag("--resume", o->resume, "Skip runs whose summary.json exists");
  cmd->add_flag("--report,!--no-report", o->report, "Run imb report on OUT at the end (default on)");
  cmd->callback([o, &exit_code] {
    try {
      std::error_code ec;
      const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
      if (ec) throw std::runtime_error("cannot find this executable: " + ec.message());
      exit_code = run_sweep(*o, exe);
    } catch (const std::exception& e) {
      std::fprintf(stderr, "imb sweep: error: %s\n", e.what());
      exit_code = 1;
    }
  });
}

}  // namespace imb
