#include "tools/experiments/sweep_plan.hpp"

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <optional>
#include <set>
#include <sstream>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include "tools/common/atomic_file.hpp"
#include "tools/common/cli_error.hpp"
#include "tools/common/folder_lock.hpp"
#include "tools/common/input_file.hpp"
#include "tools/common/run_program.hpp"
#include "tools/train/config_request.hpp"
#include "tools/train/run_folder_format.hpp"

namespace imb {
namespace fs = std::filesystem;

namespace {

constexpr const char* kPartialPrefix = ".partial-";
constexpr const char* kFailedMarker = "FAILED";
constexpr const char* kAttemptFile = "ATTEMPT";

// Variant names become folder names and Slurm output names: keep them plain.
void check_variant_name(const std::string& v) {
  const bool plain = !v.empty() && v.front() != '.' && v.find_first_not_of(
      "abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789._-") == std::string::npos;
  if (!plain) throw std::runtime_error("variant '" + v + "': only letters, digits, '.', '_' and '-' are allowed");
}

std::string read_text(const fs::path& file) {
  return read_input_file_if_present(file.string(), input_kind::kText).value_or("");
}

std::string host_name() {
  char buf[256] = {};
  gethostname(buf, sizeof buf - 1);
  return buf;
}

const SweepRunSpec* find_run(const SweepPlan& plan, const std::string& variant, int seed) {
  for (const SweepRunSpec& r : plan.runs)
    if (r.variant == variant && r.seed == seed) return &r;
  return nullptr;
}

// Every .partial-<run>-<attempt> of `run`.
std::vector<fs::path> partials_of(const SweepPlan& plan, const SweepRunSpec& run) {
  std::vector<fs::path> found;
  const std::string prefix = kPartialPrefix + run.name() + "-";
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(plan.out, ec)) {
    const std::string n = e.path().filename().string();
    // The attempt tag never contains '-', so "imb-s1-" cannot match "imb-s1-x-s2"'s folders.
    if (n.rfind(prefix, 0) == 0 && n.find('-', prefix.size()) == std::string::npos) found.push_back(e.path());
  }
  std::sort(found.begin(), found.end());
  return found;
}

// An attempt is live when its `imb train` still holds the folder's lock (even
// if the sweep that started it is gone), or its ATTEMPT file names a process
// alive on this host (the sweep, before or after the train).
bool attempt_is_live(const fs::path& partial) {
  if (FolderLock::holder(partial)) return true;
  std::istringstream in(read_input_file_if_present((partial / kAttemptFile).string(), input_kind::kText).value_or(""));
  std::string host;
  long pid = 0;
  if (!(in >> host >> pid) || host != host_name() || pid <= 0) return false;
  return kill(static_cast<pid_t>(pid), 0) == 0 || errno == EPERM;
}

RunStatus status_of(const SweepPlan& plan, const SweepRunSpec& run) {
  RunStatus s{run, RunState::not_started, ""};
  const fs::path dir = run_dir(plan, run);
  const std::optional<std::string> problem = finished_run_problem(dir);
  if (!problem) {
    s.state = RunState::done;
    return s;
  }
  std::error_code ec;
  if (fs::exists(dir, ec)) {  // a damaged run folder: counted as failed until an attempt replaces it
    s.state = RunState::failed;
    s.detail = run.name() + " is not a finished run (" + *problem + "); --resume trains it again";
  }
  for (const fs::path& p : partials_of(plan, run)) {
    s.detail = p.string();
    if (fs::exists(p / kFailedMarker)) {
      s.state = RunState::failed;
      s.detail = read_text(p / kFailedMarker);
      while (!s.detail.empty() && s.detail.back() == '\n') s.detail.pop_back();
    } else {
      s.state = attempt_is_live(p) ? RunState::running : RunState::interrupted;
    }
    if (s.state == RunState::running) break;
  }
  return s;
}

// The first value `values` holds twice, if any.
template <typename T>
const T* first_repeat(const std::vector<T>& values) {
  std::set<T> seen;
  for (const T& v : values)
    if (!seen.insert(v).second) return &v;
  return nullptr;
}

// A run named twice would be trained twice at once into one attempt folder.
void refuse_duplicates(const SweepOptions& o) {
  if (const auto* seed = first_repeat(o.seeds))
    throw cli::UsageError("--seeds: seed " + std::to_string(*seed) + " is given twice");
  if (const std::string* variant = first_repeat(o.variants))
    throw cli::UsageError("--variants: variant '" + *variant + "' is given twice");
}

nlohmann::json to_json(const SweepPlan& p) {
  nlohmann::ordered_json j;
  j["format"] = 1;
  j["imb"] = p.imb_exe.string();
  j["episodes"] = p.episodes;
  j["config"] = p.config_file;
  j["sets"] = p.sets;
  j["runs"] = nlohmann::ordered_json::array();
  for (const SweepRunSpec& r : p.runs)
    j["runs"].push_back({{"task", r.task}, {"variant", r.variant}, {"seed", r.seed}, {"name", r.name()}});
  j["slurm_jobs"] = nlohmann::ordered_json::array();
  for (const SlurmSubmission& s : p.slurm_jobs) j["slurm_jobs"].push_back({{"job", s.job_id}, {"tasks", s.tasks}});
  return j;
}

}  // namespace

SweepPlan plan_sweep(const SweepOptions& o, const fs::path& imb_exe) {
  // The command line alone is wrong here: usage errors (exit 2).
  if (o.variants.empty() || o.seeds.empty()) throw cli::UsageError("nothing to run: empty --variants or --seeds");
  refuse_duplicates(o);
  if (o.episodes < 1) throw cli::UsageError("--episodes must be >= 1");
  for (const std::string& v : o.variants) {
    try {
      check_variant_name(v);
    } catch (const std::runtime_error& e) {
      throw cli::UsageError(std::string("--variants: ") + e.what());
    }
    // Every run's configuration as `imb train` will resolve it: a bad variant,
    // --config or --set fails here, before any run starts.
    train::resolve_request({o.config_file, o.sets, v, o.seeds.front(), o.episodes, {}, {}, {}});
  }
  SweepPlan plan;
  plan.out = fs::absolute(o.out).lexically_normal();
  plan.imb_exe = imb_exe;
  plan.episodes = o.episodes;
  plan.config_file = o.config_file.empty() ? "" : fs::absolute(o.config_file).lexically_normal().string();
  plan.sets = o.sets;
  if (fs::exists(plan.out / kManifestName)) {
    const SweepPlan old = read_manifest(plan.out);
    if (old.episodes != plan.episodes || old.config_file != plan.config_file || old.sets != plan.sets)
      throw std::runtime_error((plan.out / kManifestName).string() +
                               " describes a sweep with other --episodes, --config or --set values; its runs "
                               "would mix with these: use another --out");
    plan.runs = old.runs;
    plan.slurm_jobs = old.slurm_jobs;
  }
  for (int seed : o.seeds)
    for (const std::string& v : o.variants)
      if (!find_run(plan, v, seed)) plan.runs.push_back({static_cast<int>(plan.runs.size()), v, seed});
  return plan;
}

std::vector<SweepRunSpec> requested_runs(const SweepPlan& plan, const SweepOptions& o) {
  std::vector<SweepRunSpec> runs;
  for (int seed : o.seeds)
    for (const std::string& v : o.variants)
      if (const SweepRunSpec* r = find_run(plan, v, seed)) runs.push_back(*r);
  return runs;
}

void write_manifest(const SweepPlan& plan) {
  fs::create_directories(plan.out);
  write_file_atomically(plan.out / kManifestName, to_json(plan).dump(2) + "\n");
}

SweepPlan read_manifest(const fs::path& out) {
  const fs::path file = out / kManifestName;
  const std::optional<std::string> text = read_input_file_if_present(file.string(), input_kind::kSweepManifest);
  if (!text) throw std::runtime_error(file.string() + ": cannot open (not a sweep folder?)");
  SweepPlan p;
  p.out = fs::absolute(out).lexically_normal();
  try {
    const nlohmann::json j = nlohmann::json::parse(*text);
    p.imb_exe = j.at("imb").get<std::string>();
    p.episodes = j.at("episodes").get<int>();
    p.config_file = j.at("config").get<std::string>();
    p.sets = j.at("sets").get<std::vector<std::string>>();
    for (const auto& r : j.at("runs")) {
      p.runs.push_back({r.at("task").get<int>(), r.at("variant").get<std::string>(), r.at("seed").get<int>()});
      check_variant_name(p.runs.back().variant);
      if (p.runs.back().task != static_cast<int>(p.runs.size()) - 1)
        throw std::runtime_error("runs[" + std::to_string(p.runs.size() - 1) + "]: task id out of order");
    }
    for (const auto& s : j.at("slurm_jobs"))
      p.slurm_jobs.push_back({s.at("job").get<std::string>(), s.at("tasks").get<std::vector<int>>()});
  } catch (const std::exception& e) {
    throw std::runtime_error(file.string() + ": " + e.what());
  }
  return p;
}

fs::path run_dir(const SweepPlan& plan, const SweepRunSpec& run) { return plan.out / run.name(); }

bool run_is_done(const SweepPlan& plan, const SweepRunSpec& run) { return !finished_run_problem(run_dir(plan, run)); }

fs::path begin_attempt(const SweepPlan& plan, const SweepRunSpec& run, const std::string& attempt) {
  if (attempt.empty() || attempt.find_first_of("-/") != std::string::npos)
    throw std::runtime_error("attempt tag '" + attempt + "' must be non-empty, without '-' or '/'");
  fs::create_directories(plan.out);
  for (const fs::path& stale : partials_of(plan, run)) fs::remove_all(stale);
  const fs::path partial = plan.out / (kPartialPrefix + run.name() + "-" + attempt);
  fs::create_directory(partial);
  write_file_atomically(partial / kAttemptFile, host_name() + " " + std::to_string(::getpid()) + "\n");
  return partial;
}

std::vector<std::string> train_argv(const SweepPlan& plan, const SweepRunSpec& run, const fs::path& partial) {
  std::vector<std::string> a{plan.imb_exe.string(), "train", "--variant", run.variant, "--seed",
                             std::to_string(run.seed), "--episodes", std::to_string(plan.episodes), "--quiet",
                             "--out", partial.string()};
  if (!plan.config_file.empty()) a.insert(a.end(), {"--config", plan.config_file});
  for (const std::string& s : plan.sets) a.insert(a.end(), {"--set", s});
  return a;
}

std::optional<std::string> finish_attempt(const SweepPlan& plan, const SweepRunSpec& run, const fs::path& partial,
                                          int wait_status) {
  const bool exited_ok = WIFEXITED(wait_status) && WEXITSTATUS(wait_status) == 0;
  const std::optional<std::string> problem = exited_ok ? finished_run_problem(partial) : std::nullopt;
  if (!exited_ok || problem) {
    const std::string why = run.name() + " failed: " + (exited_ok ? *problem : describe_wait_status(wait_status)) +
                            ", see " + (partial / "train.log").string();
    write_file_atomically(partial / kFailedMarker, why + "\n");
    return why;
  }
  fs::remove(partial / kAttemptFile);
  const fs::path dest = run_dir(plan, run);
  // Move an older result aside first: rename(2) does not replace a non-empty folder.
  const fs::path old = plan.out / (".old-" + run.name() + "-" + partial.filename().string());
  const bool had_old = fs::exists(dest);
  fs::remove_all(old);  // left by an attempt of the same tag that died between the two renames
  if (had_old) fs::rename(dest, old);
  fs::rename(partial, dest);
  if (had_old) fs::remove_all(old);
  return std::nullopt;
}

int run_sweep_task(const fs::path& out, int task, const std::string& attempt) {
  const SweepPlan plan = read_manifest(out);
  if (task < 0 || task >= static_cast<int>(plan.runs.size()))
    throw std::runtime_error("task " + std::to_string(task) + " is not in " + (plan.out / kManifestName).string() +
                             " (" + std::to_string(plan.runs.size()) + " runs)");
  const SweepRunSpec& run = plan.runs[static_cast<std::size_t>(task)];
  const fs::path partial = begin_attempt(plan, run, attempt);
  std::fprintf(stderr, "imb sweep-task: task %d = %s -> %s\n", task, run.name().c_str(), partial.c_str());
  const pid_t pid = spawn_logged(train_argv(plan, run, partial), partial / "train.log");
  const int status = wait_for(pid);
  if (const auto failure = finish_attempt(plan, run, partial, status)) {
    std::fprintf(stderr, "imb sweep-task: %s\n", failure->c_str());
    return 1;
  }
  std::fprintf(stderr, "imb sweep-task: %s done -> %s\n", run.name().c_str(), run_dir(plan, run).c_str());
  return 0;
}

const char* to_string(RunState s) {
  switch (s) {
    case RunState::done: return "done";
    case RunState::running: return "running";
    case RunState::pending: return "pending";
    case RunState::failed: return "failed";
    case RunState::interrupted: return "interrupted";
    case RunState::not_started: return "not started";
  }
  return "?";
}

std::vector<RunStatus> status_from_files(const SweepPlan& plan) {
  std::vector<RunStatus> out;
  for (const SweepRunSpec& r : plan.runs) out.push_back(status_of(plan, r));
  return out;
}

}  // namespace imb
