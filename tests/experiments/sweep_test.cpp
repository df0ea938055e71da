// `imb sweep` on a tiny workload of the real `imb train`: parallel children,
// logs, resume, failure reporting, --status, and the report at the end.
#include <gtest/gtest.h>

#include <fstream>

#include "tests/experiments/run_imb.hpp"
#include "tests/experiments/synthetic_run.hpp"
#include "tools/experiments/run_folder.hpp"

namespace imb {
namespace {
namespace fs = std::filesystem;

TEST(SweepCli, RunsEverySeedLogsResumesAndReports) {
  const fs::path out = test::fresh_dir("sweep") / "sweep";
  const std::string args = "sweep --episodes 3 --variants ddpg --seeds 1,2 --jobs 2 --out " + out.string();
  auto r = test::run_imb(args);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  for (const char* run : {"ddpg-s1", "ddpg-s2"}) {
    const RunFolder f = read_run_folder(out / run);
    EXPECT_EQ(f.summary.variant, "ddpg");
    EXPECT_EQ(f.summary.episodes, 3);
    EXPECT_TRUE(fs::exists(out / run / "train.log"));
  }
  EXPECT_EQ(read_run_folder(out / "ddpg-s2").summary.seed, 2);
  EXPECT_NE(r.output.find("2/2 done"), std::string::npos) << r.output;
  EXPECT_TRUE(fs::exists(out / "report.md"));
  EXPECT_TRUE(fs::exists(out / "learning_curves.png"));

  const auto before = fs::last_write_time(out / "ddpg-s1" / "summary.json");
  r = test::run_imb(args + " --resume");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("0 runs"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("2 skipped"), std::string::npos) << r.output;
  EXPECT_EQ(fs::last_write_time(out / "ddpg-s1" / "summary.json"), before);

  r = test::run_imb("sweep --status " + out.string());
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("2 runs: 2 done, 0 running"), std::string::npos) << r.output;
}

TEST(SweepCli, AFailedRunMakesTheSweepFailAndIsNamed) {
  const fs::path out = test::fresh_dir("sweep_fail") / "sweep";
  const auto r = test::run_imb("sweep --episodes 1 --variants ddpg --seeds 7 --no-report --out " + out.string(),
                               test::kRunsCannotWriteBlobs);
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.output.find("run ddpg-s7 failed: killed by signal"), std::string::npos) << r.output;
  // Nothing a report would read as a result; the log stays in the failed attempt.
  EXPECT_FALSE(fs::exists(out / "ddpg-s7"));
  int attempts = 0;
  for (const auto& e : fs::directory_iterator(out))
    if (e.path().filename().string().rfind(".partial-ddpg-s7-local", 0) == 0) {
      ++attempts;
      EXPECT_TRUE(fs::exists(e.path() / "train.log"));
      EXPECT_TRUE(fs::exists(e.path() / "FAILED"));
    }
  EXPECT_EQ(attempts, 1);

  const auto status = test::run_imb("sweep --status " + out.string());
  EXPECT_EQ(status.exit_code, 1) << status.output;
  EXPECT_NE(status.output.find("1 runs: 0 done, 0 running, 0 pending, 1 failed"), std::string::npos) << status.output;
  EXPECT_NE(status.output.find("ddpg-s7 failed: killed by signal"), std::string::npos) << status.output;
}

TEST(SweepCli, BadVariantsConfigsAndSetsAreRefusedBeforeAnyRun) {
  const fs::path root = test::fresh_dir("sweep_refused");
  std::ofstream(root / "bad.toml") << "[ddpg]\nbatch = \"many\"\n";
  const struct {
    std::string args, message;
    int exit_code;
  } cases[] = {
      {"--variants ddpg,no-such-variant", "unknown variant 'no-such-variant' (expected one of ddpg,", 2},
      {"--variants ddpg --set ddpg.batch=x", "bad value 'x' for ddpg.batch", 2},
      {"--variants ddpg --config " + (root / "bad.toml").string(), "bad.toml", 1},
  };
  for (const auto& [args, message, exit_code] : cases) {
    const fs::path out = root / "sweep";
    const auto r = test::run_imb("sweep --episodes 1 --seeds 7 " + args + " --out " + out.string());
    EXPECT_EQ(r.exit_code, exit_code) << args << "\n" << r.output;
    EXPECT_NE(r.output.find(message), std::string::npos) << r.output;
    EXPECT_FALSE(fs::exists(out)) << args << ": the sweep started";
  }
}

TEST(SweepCli, ReportMergesTwoSweepFoldersAndNamesTheFailedRun) {
  const fs::path root = test::fresh_dir("sweep_merge");
  auto r = test::run_imb("sweep --episodes 2 --variants ddpg --seeds 1 --no-report --out " + (root / "a").string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  r = test::run_imb("sweep --episodes 2 --variants ddpg --seeds 2 --no-report --out " + (root / "b").string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  r = test::run_imb("sweep --episodes 2 --variants imb --seeds 2 --no-report --out " + (root / "b").string(),
                    test::kRunsCannotWriteBlobs);
  ASSERT_NE(r.exit_code, 0) << r.output;
  r = test::run_imb("report " + (root / "a").string() + " " + (root / "b").string() + " --out " +
                    (root / "out").string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("2 runs"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("failed: imb-s2 failed"), std::string::npos) << r.output;
  // The grid spans both folders: the variant that failed in b has no seed 1 anywhere.
  EXPECT_NE(r.output.find("missing: imb seed 1: no run folder"), std::string::npos) << r.output;
  EXPECT_EQ(r.output.find("missing: ddpg"), std::string::npos) << r.output;

  // Another configuration in a third folder: refused unless asked.
  r = test::run_imb("sweep --episodes 3 --variants ddpg --seeds 3 --no-report --out " + (root / "c").string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const std::string all = "report " + (root / "a").string() + " " + (root / "c").string() + " --out " +
                          (root / "out2").string();
  r = test::run_imb(all);
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("run.episodes = 2"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("--allow-mixed"), std::string::npos) << r.output;
  r = test::run_imb(all + " --allow-mixed");
  EXPECT_EQ(r.exit_code, 0) << r.output;
}

TEST(SweepCli, RefusesAnUnknownBackendAsAUsageError) {
  const fs::path out = test::fresh_dir("sweep_backend") / "sweep";
  const auto r = test::run_imb("sweep --backend pbs --episodes 1 --variants ddpg --seeds 1 --out " + out.string());
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("--backend must be local or slurm"), std::string::npos) << r.output;
}

}  // namespace
}  // namespace imb
