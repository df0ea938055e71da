// `imb report` on run folders from several places (run_set.hpp): one commit and
// one configuration unless --allow-mixed, no variant × seed twice, and the
// missing and failed runs named.
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "tests/experiments/synthetic_run.hpp"
#include "tools/experiments/report_commands.hpp"
#include "tools/experiments/run_set.hpp"
#include "tools/experiments/sweep_plan.hpp"

namespace imb {
namespace {
namespace fs = std::filesystem;

std::string config_toml(const std::string& variant, int seed, int batch) {
  return "# imb train: resolved configuration\n\n[run]\nvariant = \"" + variant + "\"\nseed = " +
         std::to_string(seed) + "\nepisodes = 5\n\n[ddpg]\nbatch = " + std::to_string(batch) + "\n";
}

// A finished run as `imb train` writes it, with its commit and resolved config.
fs::path write_run(const fs::path& dir, const std::string& variant, int seed, const std::string& commit,
                   int batch = 256) {
  test::write_synthetic_run(dir, {variant, seed, test::ramp(10, 5)});
  nlohmann::json j = nlohmann::json::parse(test::synthetic_summary_json({variant, seed, test::ramp(10, 5)}));
  j["commit"] = commit;
  test::write_text_file(dir / "summary.json", j.dump(2));
  test::write_text_file(dir / "config.toml", config_toml(variant, seed, batch));
  return dir;
}

std::vector<RunFolder> read_all(const std::vector<fs::path>& dirs) {
  std::vector<RunFolder> runs;
  for (const fs::path& d : dirs) runs.push_back(read_run_folder(d));
  return runs;
}

TEST(RunSet, OneCommitAndConfigAcrossSeedsAndVariantsPasses) {
  const fs::path root = test::fresh_dir("runset_ok");
  const auto runs = read_all({write_run(root / "a" / "ddpg-s1", "ddpg", 1, "abc1234"),
                              write_run(root / "b" / "imb-s1", "imb", 1, "abc1234")});
  const RunSetCheck c = check_run_set({root / "a", root / "b"}, runs, {}, false);
  EXPECT_EQ(c.commits.size(), 1u);
  EXPECT_TRUE(c.config_differences.empty());
  EXPECT_TRUE(c.missing.empty());
  EXPECT_TRUE(c.failed.empty());
}

TEST(RunSet, RefusesTwoCommitsUnlessAllowed) {
  const fs::path root = test::fresh_dir("runset_commits");
  const auto runs = read_all({write_run(root / "a" / "ddpg-s1", "ddpg", 1, "abc1234"),
                              write_run(root / "b" / "ddpg-s2", "ddpg", 2, "def5678")});
  try {
    check_run_set({root / "a", root / "b"}, runs, {}, false);
    FAIL() << "mixed commits accepted";
  } catch (const RunSetError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("2 commits"), std::string::npos) << what;
    EXPECT_NE(what.find("abc1234"), std::string::npos) << what;
    EXPECT_NE(what.find("def5678"), std::string::npos) << what;
    EXPECT_NE(what.find("--allow-mixed"), std::string::npos) << what;
  }
  const RunSetCheck c = check_run_set({root / "a", root / "b"}, runs, {}, true);
  EXPECT_EQ(c.commits.size(), 2u);
}

TEST(RunSet, RefusesTwoConfigurationsAndNamesTheKey) {
  const fs::path root = test::fresh_dir("runset_config");
  const auto runs = read_all({write_run(root / "ddpg-s1", "ddpg", 1, "abc", 256),
                              write_run(root / "ddpg-s2", "ddpg", 2, "abc", 128)});
  try {
    check_run_set({root}, runs, {}, false);
    FAIL() << "mixed configurations accepted";
  } catch (const RunSetError& e) {
    EXPECT_NE(std::string(e.what()).find("ddpg.batch = 256"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("128"), std::string::npos) << e.what();
  }
  const RunSetCheck c = check_run_set({root}, runs, {}, true);
  ASSERT_EQ(c.config_differences.size(), 1u);
}

TEST(RunSet, RefusesTheSameVariantAndSeedTwice) {
  const fs::path root = test::fresh_dir("runset_dup");
  const auto runs = read_all({write_run(root / "a" / "imb-s1", "imb", 1, "abc"),
                              write_run(root / "b" / "imb-s1", "imb", 1, "abc")});
  EXPECT_THROW(check_run_set({root / "a", root / "b"}, runs, {}, true), RunSetError);
}

TEST(RunSet, NamesTheHolesOfTheVariantSeedGrid) {
  const fs::path root = test::fresh_dir("runset_grid");
  const auto runs = read_all({write_run(root / "ddpg-s1", "ddpg", 1, "abc"), write_run(root / "ddpg-s2", "ddpg", 2, "abc"),
                              write_run(root / "imb-s1", "imb", 1, "abc")});
  const RunSetCheck c = check_run_set({root}, runs, {}, false);
  ASSERT_EQ(c.missing.size(), 1u);
  EXPECT_NE(c.missing[0].find("imb seed 2"), std::string::npos) << c.missing[0];
}

TEST(RunSet, NamesFailedAndUnstartedRunsOfASweepManifest) {
  const fs::path out = test::fresh_dir("runset_manifest") / "sweep";
  SweepOptions o;
  o.variants = {"ddpg"};
  o.seeds = {1, 2, 3};
  o.episodes = 5;
  o.out = out;
  const SweepPlan plan = plan_sweep(o, "/bin/imb");
  write_manifest(plan);
  write_run(run_dir(plan, plan.runs[0]), "ddpg", 1, "abc");
  const fs::path partial = begin_attempt(plan, plan.runs[1], "slurm3");
  ASSERT_TRUE(finish_attempt(plan, plan.runs[1], partial, 1 << 8).has_value());
  const RunSetCheck c = check_run_set({out}, read_all({run_dir(plan, plan.runs[0])}), {}, false);
  ASSERT_EQ(c.failed.size(), 1u);
  EXPECT_NE(c.failed[0].find("ddpg-s2 failed"), std::string::npos) << c.failed[0];
  ASSERT_EQ(c.missing.size(), 1u);
  EXPECT_NE(c.missing[0].find("ddpg seed 3: not started"), std::string::npos) << c.missing[0];

  std::ostringstream section;
  write_run_set_section(section, c);
  const std::string text = section.str();
  EXPECT_NE(text.find("- failed: ddpg-s2 failed"), std::string::npos) << text;
  EXPECT_NE(text.find("- missing: ddpg seed 3"), std::string::npos) << text;
  EXPECT_NE(text.find("`abc`"), std::string::npos) << text;
}

// The check is part of `imb report` itself: refused before anything is written, or reported in report.md.
TEST(RunSet, ReportRefusesMixedCommitsAndWritesThemDownWhenAllowed) {
  const fs::path root = test::fresh_dir("runset_report");
  write_run(root / "runs" / "ddpg-s1", "ddpg", 1, "abc1234");
  write_run(root / "runs" / "ddpg-s2", "ddpg", 2, "def5678");
  ReportOptions o;
  o.dirs = {root / "runs"};
  o.out = root / "out";
  o.render = false;
  EXPECT_THROW(write_report(o), RunSetError);
  EXPECT_FALSE(fs::exists(root / "out" / "report.md"));
  o.allow_mixed = true;
  write_report(o);
  std::ifstream in(root / "out" / "report.md");
  const std::string text((std::istreambuf_iterator<char>(in)), {});
  EXPECT_NE(text.find("**Mixed commits**"), std::string::npos) << text;
}

}  // namespace
}  // namespace imb
