// Output folders (docs/cli.md, "Output folders"): one command at a time per
// folder, a run folder never mixes two runs' files, a sweep counts a run as
// done only when its folder is complete, and a killed sweep leaves no
// `imb train` running. Runs the built imb on tiny workloads.
#include <gtest/gtest.h>
#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <fstream>
#include <functional>
#include <map>
#include <set>
#include <thread>

#include "tests/experiments/run_imb.hpp"
#include "tests/experiments/synthetic_run.hpp"
#include "tools/experiments/run_folder.hpp"
#include "tests/support/test_files.hpp"

using imb_test::slurp;

namespace imb {
namespace {
namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

// Starts `imb ARGS...` in the background, output to `log`; returns its pid.
pid_t start_imb(const std::vector<std::string>& args, const fs::path& log) {
  std::vector<std::string> all{IMB_EXE};
  all.insert(all.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (std::string& a : all) argv.push_back(a.data());
  argv.push_back(nullptr);
  const pid_t pid = fork();
  if (pid == 0) {
    const int fd = open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    dup2(fd, STDOUT_FILENO);
    dup2(fd, STDERR_FILENO);
    execv(argv[0], argv.data());
    _exit(127);
  }
  return pid;
}

bool wait_until(const std::function<bool()>& done, double seconds) {
  const auto end = Clock::now() + std::chrono::duration<double>(seconds);
  while (Clock::now() < end) {
    if (done()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return done();
}

// /proc/PID/stat: "pid (comm) state ppid ..."; a zombie has finished.
bool running(pid_t pid) {
  std::ifstream in("/proc/" + std::to_string(pid) + "/stat");
  std::string stat((std::istreambuf_iterator<char>(in)), {});
  const std::size_t close = stat.rfind(')');
  return close != std::string::npos && close + 2 < stat.size() && stat[close + 2] != 'Z';
}

std::set<pid_t> children_of(pid_t parent) {
  std::set<pid_t> kids;
  for (const auto& e : fs::directory_iterator("/proc")) {
    const std::string name = e.path().filename().string();
    if (name.find_first_not_of("0123456789") != std::string::npos) continue;
    std::ifstream in(e.path() / "stat");
    std::string stat((std::istreambuf_iterator<char>(in)), {});
    const std::size_t close = stat.rfind(')');
    if (close == std::string::npos) continue;
    char state = 0;
    long ppid = 0;
    if (std::sscanf(stat.c_str() + close + 1, " %c %ld", &state, &ppid) == 2 && ppid == parent && state != 'Z')
      kids.insert(static_cast<pid_t>(std::stol(name)));
  }
  return kids;
}

// `imb train` has written config.toml somewhere in `dir` (its first file).
bool wrote_config(const fs::path& dir) {
  std::error_code ec;
  for (fs::recursive_directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec))
    if (it->path().filename() == "config.toml") return true;
  return false;
}

// Kills what a test started and is still running (the code under test may have failed).
void kill_all(const std::set<pid_t>& pids) {
  for (pid_t p : pids)
    if (running(p)) kill(p, SIGKILL);
}

// One `imb train` at a time into a folder: the second fails at once, naming
// the folder and the first one's pid, and leaves the first one's files alone.
TEST(OutputFolders, ASecondTrainIntoTheSameFolderFailsAtOnce) {
  const fs::path root = test::fresh_dir("lock_train");
  const fs::path out = root / "run";
  const pid_t first = start_imb({"train", "--variant", "ddpg", "--episodes", "400", "--quiet", "--out", out.string()},
                                root / "first.log");
  const bool started = wait_until([&] { return wrote_config(out); }, 20);
  const auto t0 = Clock::now();
  const auto second = test::run_imb("train --variant ddpg --episodes 2 --quiet --out " + out.string(), "timeout 20 ");
  const double seconds = std::chrono::duration<double>(Clock::now() - t0).count();
  const bool first_still_running = running(first);
  kill(first, SIGKILL);
  waitpid(first, nullptr, 0);
  ASSERT_TRUE(started) << slurp(root / "first.log");
  EXPECT_EQ(second.exit_code, 1) << second.output;
  EXPECT_NE(second.output.find("imb train: error: " + out.string() + " is in use by another imb (pid " +
                               std::to_string(first) + ")"),
            std::string::npos)
      << second.output;
  EXPECT_LT(seconds, 5.0);
  EXPECT_TRUE(first_still_running);
}

// A re-run into a finished folder that dies part-way (here: the file size
// limit kills it at its first blob) leaves the previous run whole: the
// folder never holds an old deployed.imb beside a new config.toml.
TEST(OutputFolders, AnInterruptedRerunLeavesThePreviousRunWhole) {
  const fs::path out = test::fresh_dir("rerun") / "run";
  const std::string args = "train --variant ddpg --episodes 2 --quiet --set eval.episodes=1 --out " + out.string();
  auto r = test::run_imb(args);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  test::write_text_file(out / "deployed.imb", slurp(out / "best.imb"));  // as if it had passed
  std::map<std::string, std::string> before;
  for (const auto& e : fs::directory_iterator(out)) before[e.path().filename().string()] = slurp(e.path());

  r = test::run_imb("train --variant ddpg --seed 2 --episodes 2 --quiet --out " + out.string(),
                    test::kRunsCannotWriteBlobs);
  EXPECT_NE(r.exit_code, 0) << r.output;
  for (const auto& [name, content] : before) EXPECT_EQ(slurp(out / name), content) << name << " changed";

  // The next run into the folder clears what the killed one left and replaces the old run whole.
  r = test::run_imb(args + " --set eval.episodes=0");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  std::set<std::string> names;
  for (const auto& e : fs::directory_iterator(out)) names.insert(e.path().filename().string());
  EXPECT_EQ(names, (std::set<std::string>{"best.imb", "config.toml", "episodes.csv", "final.imb", "gate.csv",
                                          "summary.json"}));
  EXPECT_NE(slurp(out / "config.toml"), before["config.toml"]) << "the new run's config";
}

TEST(OutputFolders, ASweepRefusesASeedOrVariantGivenTwice) {
  const fs::path out = test::fresh_dir("sweep_dup") / "sweep";
  for (const std::string grid : {"--variants ddpg --seeds 3,3", "--variants ddpg,imb,ddpg --seeds 3"}) {
    const auto r = test::run_imb("sweep " + grid + " --episodes 1 -j2 --no-report --out " + out.string(), "timeout 30 ");
    EXPECT_EQ(r.exit_code, 2) << grid << "\n" << r.output;
    EXPECT_NE(r.output.find("is given twice"), std::string::npos) << r.output;
    EXPECT_FALSE(fs::exists(out)) << "nothing created";
  }
}

// --resume and --status read a run as done only when its folder is complete
// and its files read back; a damaged one is trained again.
TEST(OutputFolders, ResumeAndStatusRetrainADamagedRunFolder) {
  const fs::path out = test::fresh_dir("sweep_damaged") / "sweep";
  const std::string args =
      "sweep --variants ddpg --seeds 1 --episodes 2 --set eval.episodes=0 --no-report --out " + out.string();
  auto r = test::run_imb(args);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const fs::path run = out / "ddpg-s1";
  const std::string summary = slurp(run / "summary.json");
  const std::function<void()> damages[] = {
      [&] { test::write_text_file(run / "summary.json", summary.substr(0, summary.size() / 2)); },
      [&] { test::write_text_file(run / "summary.json", "garbage\n"); },
      [&] { fs::remove(run / "episodes.csv"); },
  };
  for (const auto& damage : damages) {
    damage();
    r = test::run_imb("sweep --status " + out.string());
    EXPECT_EQ(r.exit_code, 1) << r.output;
    EXPECT_NE(r.output.find("1 runs: 0 done"), std::string::npos) << r.output;
    r = test::run_imb(args + " --resume");
    ASSERT_EQ(r.exit_code, 0) << r.output;
    EXPECT_NE(r.output.find("1 runs (1 variants × 1 seeds, 0 skipped"), std::string::npos) << r.output;
    EXPECT_EQ(read_run_folder(run).summary.seed, 1);
  }
}

TEST(OutputFolders, ReportRefusesARunWithoutEpisodes) {
  const fs::path run = test::fresh_dir("report_header_only") / "imb-s1";
  test::write_synthetic_run(run, {"imb", 1, test::ramp(10, 5)});
  test::write_text_file(run / "episodes.csv", std::string(train::kEpisodesHeader) + "\n");
  const auto r = test::run_imb("report " + run.string() + " --out " + (run.parent_path() / "report").string());
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find((run / "episodes.csv").string() + ": no episodes"), std::string::npos) << r.output;
}

// Starts a two-run sweep and returns its pid once both `imb train` children run.
pid_t start_sweep(const fs::path& out, std::set<pid_t>& trains) {
  const pid_t sweep = start_imb({"sweep", "--variants", "ddpg,imb", "--seeds", "1", "--episodes", "400", "-j2",
                                 "--no-report", "--out", out.string()},
                                out.parent_path() / "sweep.log");
  wait_until([&] { return (trains = children_of(sweep)).size() == 2; }, 20);
  return sweep;
}

// SIGKILL cannot be forwarded: the children notice their parent died.
TEST(OutputFolders, AKilledSweepLeavesNoTrainRunning) {
  const fs::path out = test::fresh_dir("sweep_kill9") / "sweep";
  std::set<pid_t> trains;
  const pid_t sweep = start_sweep(out, trains);
  ASSERT_EQ(trains.size(), 2u) << slurp(out.parent_path() / "sweep.log");
  kill(sweep, SIGKILL);
  waitpid(sweep, nullptr, 0);
  const bool gone = wait_until([&] { return !running(*trains.begin()) && !running(*trains.rbegin()); }, 5);
  kill_all(trains);
  EXPECT_TRUE(gone) << "imb train children outlived the killed sweep";
  wait_until([&] { return !running(*trains.begin()) && !running(*trains.rbegin()); }, 5);
  const auto r = test::run_imb("sweep --status " + out.string());
  EXPECT_NE(r.output.find("2 runs: 0 done, 0 running, 0 pending, 0 failed, 2 interrupted"), std::string::npos)
      << r.output;
}

// SIGTERM (and SIGINT) are forwarded: the sweep stops its children, waits for
// them, and says so.
TEST(OutputFolders, ATerminatedSweepStopsItsTrainsFirst) {
  const fs::path out = test::fresh_dir("sweep_term") / "sweep";
  std::set<pid_t> trains;
  const pid_t sweep = start_sweep(out, trains);
  ASSERT_EQ(trains.size(), 2u) << slurp(out.parent_path() / "sweep.log");
  kill(sweep, SIGTERM);
  int status = 0;
  const bool exited = wait_until([&] { return waitpid(sweep, &status, WNOHANG) == sweep; }, 10);
  const bool trains_gone = !running(*trains.begin()) && !running(*trains.rbegin());
  kill_all(trains);
  if (!exited) kill(sweep, SIGKILL), waitpid(sweep, &status, 0);
  ASSERT_TRUE(exited);
  EXPECT_TRUE(trains_gone) << "the sweep exited before its children";
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 1) << status;
  EXPECT_NE(slurp(out.parent_path() / "sweep.log").find("interrupted by signal 15"), std::string::npos)
      << slurp(out.parent_path() / "sweep.log");
}

}  // namespace
}  // namespace imb
