// The life of one sweep run in its folder (sweep_plan.hpp) and the Slurm job
// script and command line (slurm_backend.hpp), without Slurm: attempts are
// written whole or not at all, stale attempts are cleared, states are read back,
// and every path reaches the program exactly as given.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <fstream>

#include "tests/experiments/synthetic_run.hpp"
#include "tools/common/cli_error.hpp"
#include "tools/common/folder_lock.hpp"
#include "tools/experiments/run_folder.hpp"
#include "tools/experiments/slurm_backend.hpp"
#include "tools/experiments/sweep_plan.hpp"
#include "tests/support/test_files.hpp"

using imb_test::slurp;

namespace imb {
namespace {
namespace fs = std::filesystem;

constexpr int kExitedZero = 0;            // a wait status: exit code 0
constexpr int kExitedOne = 1 << 8;        // a wait status: exit code 1

SweepOptions two_by_two(const fs::path& out) {
  SweepOptions o;
  o.variants = {"ddpg", "imb"};
  o.seeds = {1, 2};
  o.episodes = 5;
  o.out = out;
  o.sets = {"run.record_wall_time=false"};
  return o;
}

// What `imb train` leaves in a folder it finished.
void fake_finished_training(const fs::path& dir, const std::string& variant, int seed) {
  test::write_finished_run(dir, {variant, seed, test::ramp(10, 5)}, IMB_TEST_DATA_DIR "/trained_cartpole.imb");
}

bool has_hidden_entry(const fs::path& dir) {
  for (const auto& e : fs::directory_iterator(dir))
    if (e.path().filename().string().front() == '.' && e.path().filename() != kManifestName) return true;
  return false;
}

TEST(SweepPlan, TaskIdsFollowTheManifestAndSurviveAnExtension) {
  const fs::path out = test::fresh_dir("plan_ext") / "sweep";
  SweepOptions o = two_by_two(out);
  const SweepPlan first = plan_sweep(o, "/bin/imb");
  ASSERT_EQ(first.runs.size(), 4u);
  // Seed-major: the first tasks already compare every variant.
  EXPECT_EQ(first.runs[0].name(), "ddpg-s1");
  EXPECT_EQ(first.runs[1].name(), "imb-s1");
  EXPECT_EQ(first.runs[3].name(), "imb-s2");
  write_manifest(first);

  o.seeds = {3, 1};
  const SweepPlan second = plan_sweep(o, "/bin/imb");
  ASSERT_EQ(second.runs.size(), 6u);
  EXPECT_EQ(second.runs[1].name(), "imb-s1") << "an existing run keeps its task id";
  EXPECT_EQ(second.runs[4].name(), "ddpg-s3");
  EXPECT_EQ(second.runs[5].task, 5);
  const auto asked = requested_runs(second, o);
  ASSERT_EQ(asked.size(), 4u);
  EXPECT_EQ(asked[0].name(), "ddpg-s3");
  EXPECT_EQ(asked[3].name(), "imb-s1");

  write_manifest(second);
  const SweepPlan back = read_manifest(out);
  ASSERT_EQ(back.runs.size(), 6u);
  EXPECT_EQ(back.runs[4].name(), "ddpg-s3");
  EXPECT_EQ(back.sets, o.sets);
  EXPECT_EQ(back.episodes, 5);
}

TEST(SweepPlan, RefusesToMixOtherSettingsIntoAnExistingSweep) {
  const fs::path out = test::fresh_dir("plan_mix") / "sweep";
  SweepOptions o = two_by_two(out);
  write_manifest(plan_sweep(o, "/bin/imb"));
  o.episodes = 6;
  EXPECT_THROW(plan_sweep(o, "/bin/imb"), std::runtime_error);
  o.episodes = 5;
  o.sets.push_back("ddpg.batch=64");
  EXPECT_THROW(plan_sweep(o, "/bin/imb"), std::runtime_error);
}

TEST(SweepPlan, RefusesVariantNamesThatAreNotPlainFolderNames) {
  SweepOptions o = two_by_two(test::fresh_dir("plan_names") / "sweep");
  for (const char* bad : {"../x", "a/b", ".hidden", "a b", ""}) {
    o.variants = {bad};
    EXPECT_THROW(plan_sweep(o, "/bin/imb"), cli::UsageError) << bad;  // the command line alone is wrong: exit 2
  }
}

TEST(SweepAttempt, AFailedAttemptNeverBecomesARunFolder) {
  const fs::path out = test::fresh_dir("attempt_fail") / "sweep";
  const SweepPlan plan = plan_sweep(two_by_two(out), "/bin/imb");
  const SweepRunSpec& run = plan.runs[0];
  const fs::path partial = begin_attempt(plan, run, "slurm77");
  fake_finished_training(partial, run.variant, run.seed);  // complete files, but the process failed
  const auto failure = finish_attempt(plan, run, partial, kExitedOne);
  ASSERT_TRUE(failure.has_value());
  EXPECT_NE(failure->find("ddpg-s1 failed: exit code 1"), std::string::npos) << *failure;
  EXPECT_FALSE(fs::exists(run_dir(plan, run)));
  EXPECT_FALSE(run_is_done(plan, run));
  const auto status = status_from_files(plan);
  EXPECT_EQ(status[0].state, RunState::failed);
  EXPECT_EQ(status[0].detail, *failure);

  // The report, given the sweep folder, must not read the attempt as a result.
  fake_finished_training(run_dir(plan, plan.runs[1]), plan.runs[1].variant, plan.runs[1].seed);
  std::vector<fs::path> skipped;
  const auto found = find_run_folders({out}, skipped);
  ASSERT_EQ(found.size(), 1u);
  EXPECT_EQ(found[0].filename(), "imb-s1");
  EXPECT_TRUE(skipped.empty());
}

TEST(SweepAttempt, ARerunClearsStaleAttemptsAndReplacesTheOldResult) {
  const fs::path out = test::fresh_dir("attempt_rerun") / "sweep";
  const SweepPlan plan = plan_sweep(two_by_two(out), "/bin/imb");
  const SweepRunSpec& run = plan.runs[3];
  const fs::path stale = begin_attempt(plan, run, "slurm5");
  test::write_text_file(stale / "episodes.csv", "half a file");
  fake_finished_training(run_dir(plan, run), run.variant, 99);  // an older result

  const fs::path fresh = begin_attempt(plan, run, "slurm6");
  EXPECT_FALSE(fs::exists(stale)) << "a re-run task starts clean";
  fake_finished_training(fresh, run.variant, run.seed);
  test::write_text_file(fresh / "train.log", "log\n");
  EXPECT_FALSE(finish_attempt(plan, run, fresh, kExitedZero).has_value());
  EXPECT_FALSE(fs::exists(fresh));
  EXPECT_EQ(read_run_folder(run_dir(plan, run)).summary.seed, run.seed) << "the new result replaced the old";
  EXPECT_FALSE(fs::exists(run_dir(plan, run) / "ATTEMPT"));
  EXPECT_TRUE(fs::exists(run_dir(plan, run) / "train.log"));
  EXPECT_FALSE(has_hidden_entry(out)) << "nothing left behind";
  EXPECT_EQ(status_from_files(plan)[3].state, RunState::done);
}

TEST(SweepAttempt, ExitCodeZeroWithoutSummaryIsAFailure) {
  const fs::path out = test::fresh_dir("attempt_nosummary") / "sweep";
  const SweepPlan plan = plan_sweep(two_by_two(out), "/bin/imb");
  const fs::path partial = begin_attempt(plan, plan.runs[0], "local1");
  EXPECT_TRUE(finish_attempt(plan, plan.runs[0], partial, kExitedZero).has_value());
  EXPECT_FALSE(fs::exists(run_dir(plan, plan.runs[0])));
}

TEST(SweepStatus, TellsARunningAttemptFromAnInterruptedOne) {
  const fs::path out = test::fresh_dir("status_live") / "sweep";
  const SweepPlan plan = plan_sweep(two_by_two(out), "/bin/imb");
  begin_attempt(plan, plan.runs[0], "local1");  // ATTEMPT names this live process
  const fs::path dead = begin_attempt(plan, plan.runs[1], "slurm9");
  // A process that has exited and been reaped: its pid names nobody.
  const pid_t child = fork();
  if (child == 0) _exit(0);
  int st = 0;
  waitpid(child, &st, 0);
  char host[256] = {};
  gethostname(host, sizeof host - 1);
  test::write_text_file(dead / "ATTEMPT", std::string(host) + " " + std::to_string(child) + "\n");
  const auto status = status_from_files(plan);
  EXPECT_EQ(status[0].state, RunState::running);
  EXPECT_EQ(status[1].state, RunState::interrupted);
  EXPECT_EQ(status[2].state, RunState::not_started);
}

// The sweep that started an attempt is gone, but its `imb train` still holds
// the attempt folder's lock: the run is running, not interrupted.
TEST(SweepStatus, AnAttemptWhoseTrainLivesOnIsRunning) {
  const fs::path out = test::fresh_dir("status_orphan") / "sweep";
  const SweepPlan plan = plan_sweep(two_by_two(out), "/bin/imb");
  const fs::path partial = begin_attempt(plan, plan.runs[0], "local1");
  const pid_t child = fork();  // a sweep that has exited and been reaped
  if (child == 0) _exit(0);
  waitpid(child, nullptr, 0);
  char host[256] = {};
  gethostname(host, sizeof host - 1);
  test::write_text_file(partial / "ATTEMPT", std::string(host) + " " + std::to_string(child) + "\n");
  {
    const FolderLock train(partial);  // what `imb train --out PARTIAL` holds while it runs
    EXPECT_EQ(status_from_files(plan)[0].state, RunState::running);
  }
  EXPECT_EQ(status_from_files(plan)[0].state, RunState::interrupted);
}

// Done means complete and readable (finished_run_problem), not just summary.json.
TEST(SweepStatus, ADamagedRunFolderIsNotDone) {
  const fs::path out = test::fresh_dir("status_damaged") / "sweep";
  const SweepPlan plan = plan_sweep(two_by_two(out), "/bin/imb");
  const SweepRunSpec& run = plan.runs[0];
  const fs::path dir = run_dir(plan, run);
  const struct {
    std::string file, content;  // content "" = the file is removed
  } damages[] = {{"summary.json", "{\"variant\": \"ddpg\", \"se"}, {"summary.json", "garbage"},
                 {"episodes.csv", ""}, {"episodes.csv", std::string(train::kEpisodesHeader) + "\n"},
                 {"gate.csv", ""}, {"best.imb", "not a blob"}};
  for (const auto& d : damages) {
    fake_finished_training(dir, run.variant, run.seed);
    ASSERT_TRUE(run_is_done(plan, run));
    if (d.content.empty()) fs::remove(dir / d.file);
    else test::write_text_file(dir / d.file, d.content);
    EXPECT_FALSE(run_is_done(plan, run)) << d.file << " '" << d.content << "'";
    const RunStatus s = status_from_files(plan)[0];
    EXPECT_EQ(s.state, RunState::failed) << d.file;
    EXPECT_NE(s.detail.find((dir / d.file).string()), std::string::npos) << s.detail;
  }
}

TEST(SweepPlan, RefusesASeedOrAVariantGivenTwice) {
  const fs::path out = test::fresh_dir("plan_dup") / "sweep";
  SweepOptions o = two_by_two(out);
  o.seeds = {1, 2, 1};
  EXPECT_THROW(plan_sweep(o, "/bin/imb"), cli::UsageError);
  o = two_by_two(out);
  o.variants = {"imb", "ddpg", "imb"};
  EXPECT_THROW(plan_sweep(o, "/bin/imb"), cli::UsageError);
}

TEST(SlurmBackend, ArraySpecCollapsesRuns) {
  EXPECT_EQ(array_spec({0, 1, 2, 3}), "0-3");
  EXPECT_EQ(array_spec({7, 0, 2, 5, 6}), "0,2,5-7");
  EXPECT_EQ(array_spec({4}), "4");
}

TEST(SlurmBackend, SbatchGetsResourcesAndEscapedOutputPattern) {
  SweepOptions o = two_by_two("/shared/100% runs");
  o.cpus_per_task = 2;
  o.time = "00:10:00";
  o.partition = "short";
  o.mem = "2G";
  const SweepPlan plan = plan_sweep(o, "/bin/imb");
  const auto argv = sbatch_argv(plan, {0, 1, 3}, o, "/shared/100% runs/.slurm/sweep.sbatch");
  auto has = [&](const std::string& a) { return std::find(argv.begin(), argv.end(), a) != argv.end(); };
  EXPECT_EQ(argv.front(), "sbatch");
  EXPECT_TRUE(has("--array=0-1,3"));
  EXPECT_TRUE(has("--cpus-per-task=2"));
  EXPECT_TRUE(has("--time=00:10:00"));
  EXPECT_TRUE(has("--partition=short"));
  EXPECT_TRUE(has("--mem=2G"));
  EXPECT_TRUE(has("--output=/shared/100%% runs/.slurm/%A_%a.out")) << "a literal % is %% for sbatch";
  EXPECT_EQ(argv.back(), "/shared/100% runs/.slurm/sweep.sbatch");
  o.time.clear();
  const auto plain = sbatch_argv(plan, {0}, o, "s");
  EXPECT_EQ(std::count_if(plain.begin(), plain.end(), [](const std::string& a) { return a.rfind("--time", 0) == 0; }), 0);
}

// The job script run by a real /bin/sh hands the stand-in "imb" exactly the
// sweep folder and the task id, whatever quotes, spaces or $ the paths hold.
TEST(SlurmBackend, JobScriptQuotesEveryPath) {
  const fs::path root = test::fresh_dir("job_script") / "it's a \"dir\" $HOME `x`";
  fs::create_directories(root);
  const fs::path fake_imb = root / "fake imb";
  const fs::path record = root / "args.txt";
  test::write_text_file(fake_imb, "#!/bin/sh\nfor a in \"$@\"; do printf '%s\\n' \"$a\"; done > \"$IMB_TEST_RECORD\"\n");
  fs::permissions(fake_imb, fs::perms::owner_all);
  SweepOptions o = two_by_two(root / "sweep; rm -rf x");
  const SweepPlan plan = plan_sweep(o, fake_imb);
  const fs::path script = root / "job.sbatch";
  test::write_text_file(script, job_script_text(plan));
  setenv("IMB_TEST_RECORD", record.c_str(), 1);
  setenv("SLURM_ARRAY_TASK_ID", "3", 1);
  const pid_t pid = fork();
  if (pid == 0) {
    execl("/bin/sh", "sh", script.c_str(), static_cast<char*>(nullptr));
    _exit(127);
  }
  int st = 0;
  waitpid(pid, &st, 0);
  ASSERT_TRUE(WIFEXITED(st) && WEXITSTATUS(st) == 0) << job_script_text(plan);
  EXPECT_EQ(slurp(record), "sweep-task\n" + plan.out.string() + "\n3\n") << job_script_text(plan);
}

}  // namespace
}  // namespace imb
