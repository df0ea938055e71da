// The run-folder reader on synthetic folders: what it reads, and that every
// kind of damage is refused with the file and line named.
#include <gtest/gtest.h>

#include <cmath>

#include "tests/experiments/synthetic_run.hpp"
#include "tools/experiments/run_folder.hpp"

namespace imb {
namespace {
namespace fs = std::filesystem;
using test::SyntheticRun;

// The reader's error message for a folder whose episodes.csv is `csv`.
std::string csv_error(const std::string& name, const std::string& csv) {
  const fs::path dir = test::fresh_dir(name);
  test::write_text_file(dir / "episodes.csv", csv);
  try {
    read_episodes_csv(dir / "episodes.csv");
  } catch (const RunFolderError& e) {
    return e.what();
  }
  return "(no error)";
}

std::string json_error(const std::string& name, const std::string& json) {
  const fs::path dir = test::fresh_dir(name);
  test::write_text_file(dir / "summary.json", json);
  try {
    read_summary_json(dir / "summary.json");
  } catch (const RunFolderError& e) {
    return e.what();
  }
  return "(no error)";
}

const std::string kHeader = imb::train::kEpisodesHeader;

TEST(RunFolder, ReadsEveryFieldOfASyntheticRun) {
  const fs::path dir = test::fresh_dir("reads");
  SyntheticRun run{"mb-var", 30, {12, 30, 45}, 2};
  test::write_synthetic_run(dir, run);
  const RunFolder f = read_run_folder(dir);
  ASSERT_EQ(f.episodes.size(), 4u);  // 3 real + 1 sim after the 2nd
  EXPECT_EQ(f.episodes[0].episode, 1);
  EXPECT_EQ(f.episodes[0].kind, EpisodeKind::real);
  EXPECT_EQ(f.episodes[1].steps, 30);
  EXPECT_EQ(f.episodes[1].avg40_real, 21.0);
  EXPECT_EQ(f.episodes[2].kind, EpisodeKind::sim);
  EXPECT_EQ(f.episodes[2].real_index, 2);
  EXPECT_EQ(f.episodes[2].pt_mode, PtMode::ve_training);
  EXPECT_EQ(f.episodes[2].ve_loss, 0.0125);
  EXPECT_TRUE(std::isnan(f.episodes[0].ve_loss));  // written empty
  EXPECT_EQ(f.episodes[3].real_steps_total, 12 + 30 + 45);
  EXPECT_EQ(f.episodes[3].avg40_real, (12.0 + 30 + 45) / 3);
  EXPECT_EQ(f.summary.variant, "mb-var");
  EXPECT_EQ(f.summary.seed, 30);
  EXPECT_EQ(f.summary.episodes, 3);
  EXPECT_EQ(f.summary.real_steps_total, 87);
  EXPECT_EQ(f.summary.wall_s, 12.5);
  EXPECT_EQ(f.summary.config_file, "config.toml");
  ASSERT_EQ(f.summary.reach.size(), kReachLevels.size());
  EXPECT_EQ(f.summary.reach.at(500).episode, 7);
  EXPECT_EQ(f.summary.reach.at(500).real_steps, 1234);
  EXPECT_FALSE(f.summary.reach.at(1900).episode.has_value());
  EXPECT_FALSE(f.summary.reach.at(1900).real_steps.has_value());
}

TEST(RunFolder, AcceptsNanVeLossAndCrlfLineEnds) {
  const std::string csv = kHeader + "\r\n1,real,1,20,20,20,0,off,nan,20,0.5\r\n2,real,2,40,40,30,0,armed,-nan,60,1\r\n";
  const fs::path dir = test::fresh_dir("nan");
  test::write_text_file(dir / "episodes.csv", csv);
  const auto rows = read_episodes_csv(dir / "episodes.csv");
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_TRUE(std::isnan(rows[0].ve_loss));
  EXPECT_EQ(rows[1].pt_mode, PtMode::armed);
  EXPECT_EQ(rows[1].wall_s, 1.0);
}

TEST(RunFolder, RefusesAWrongHeaderOnLineOne) {
  const std::string e = csv_error("header", "episode,kind,steps\n1,real,1\n");
  EXPECT_NE(e.find("episodes.csv:1:"), std::string::npos) << e;
  EXPECT_NE(e.find("header"), std::string::npos) << e;
}

TEST(RunFolder, NamesTheLineOfAShortRow) {
  const std::string e = csv_error("short", kHeader + "\n1,real,1,20,20,20,0,off,,20,0.5\n2,real,2,40,40\n");
  EXPECT_NE(e.find("episodes.csv:3: expected 11 fields, got 5"), std::string::npos) << e;
}

TEST(RunFolder, NamesTheColumnOfABadValue) {
  EXPECT_NE(csv_error("kind", kHeader + "\n1,fake,1,20,20,20,0,off,,20,0.5\n").find("episodes.csv:2: column kind"),
            std::string::npos);
  EXPECT_NE(csv_error("steps", kHeader + "\n1,real,1,2x,20,20,0,off,,20,0.5\n").find("episodes.csv:2: column steps"),
            std::string::npos);
  EXPECT_NE(csv_error("avg", kHeader + "\n1,real,1,20,20,abc,0,off,,20,0.5\n").find("column avg40_real"),
            std::string::npos);
  EXPECT_NE(csv_error("pt", kHeader + "\n1,real,1,20,20,20,0,on,,20,0.5\n").find("column pt_mode"),
            std::string::npos);
}

TEST(RunFolder, RefusesInconsistentCounters) {
  const std::string ok1 = "\n1,real,1,20,20,20,0,off,,20,0.5\n";
  EXPECT_NE(csv_error("order", kHeader + ok1 + "3,real,2,20,20,20,0,off,,40,0.5\n").find("episodes.csv:3: episode 3 out of order"),
            std::string::npos);
  EXPECT_NE(csv_error("realidx", kHeader + ok1 + "2,sim,2,20,20,20,0,off,,20,0.5\n").find("episodes.csv:3: real_index"),
            std::string::npos);
  EXPECT_NE(csv_error("steps", kHeader + ok1 + "2,real,2,20,20,20,0,off,,50,0.5\n").find("episodes.csv:3: real_steps_total"),
            std::string::npos);
}

TEST(RunFolder, RefusesAnEmptyFile) {
  EXPECT_NE(csv_error("empty", "").find("empty"), std::string::npos);
}

TEST(RunFolder, SummaryErrorsNameTheFileAndTheProblem) {
  const std::string good = test::synthetic_summary_json({"imb", 1, {10}, 0});
  EXPECT_EQ(json_error("good", good), "(no error)");

  const std::string syntax = json_error("syntax", "{\"variant\": \"imb\",\n \"seed\": }\n");
  EXPECT_NE(syntax.find("summary.json"), std::string::npos) << syntax;
  EXPECT_NE(syntax.find("line 2"), std::string::npos) << syntax;

  std::string no_seed = good;
  no_seed.replace(no_seed.find("\"seed\""), 6, "\"seeds\"");
  const std::string missing = json_error("missing", no_seed);
  EXPECT_NE(missing.find("summary.json: missing key 'seed'"), std::string::npos) << missing;

  std::string bad_type = good;
  bad_type.replace(bad_type.find("\"imb\""), 5, "42");
  EXPECT_NE(json_error("type", bad_type).find("key 'variant'"), std::string::npos);

  std::string no_level = good;
  no_level.replace(no_level.find("\"1900\""), 6, "\"2000\"");
  EXPECT_NE(json_error("level", no_level).find("reach: missing level '1900'"), std::string::npos);
}

TEST(RunFolder, NullNumbersInTheSummaryReadAsNan) {
  // nlohmann_json writes a NaN double as null.
  std::string json = test::synthetic_summary_json({"imb", 1, {10}, 0});
  json.replace(json.find("\"final_avg40\": 1.0"), 18, "\"final_avg40\": null");
  const fs::path dir = test::fresh_dir("null");
  test::write_text_file(dir / "summary.json", json);
  EXPECT_TRUE(std::isnan(read_summary_json(dir / "summary.json").final_avg40));
}

TEST(RunFolder, MissingSummaryIsAnErrorForAnExplicitFolder) {
  const fs::path dir = test::fresh_dir("nosummary");
  test::write_text_file(dir / "episodes.csv", test::synthetic_episodes_csv({"imb", 1, {10, 20}, 0}));
  EXPECT_THROW(read_run_folder(dir), RunFolderError);
}

TEST(RunFolder, FindsRunFoldersOneLevelDownAndSkipsUnfinishedOnes) {
  const fs::path root = test::fresh_dir("find");
  test::write_synthetic_run(root / "imb-s2", {"imb", 2, {10}, 0});
  test::write_synthetic_run(root / "imb-s1", {"imb", 1, {10}, 0});
  test::write_text_file(root / "ddpg-s1" / "episodes.csv", test::synthetic_episodes_csv({"ddpg", 1, {5}, 0}));
  test::write_text_file(root / "notes" / "readme.txt", "not a run");
  test::write_synthetic_run(root / "deeper" / "x" / "imb-s9", {"imb", 9, {10}, 0});  // two levels: not found

  std::vector<fs::path> skipped;
  const auto found = find_run_folders({root}, skipped);
  ASSERT_EQ(found.size(), 2u);
  EXPECT_EQ(found[0].filename(), "imb-s1");  // sorted
  EXPECT_EQ(found[1].filename(), "imb-s2");
  ASSERT_EQ(skipped.size(), 1u);
  EXPECT_EQ(skipped[0].filename(), "ddpg-s1");

  // A run folder named directly is taken as it is.
  skipped.clear();
  EXPECT_EQ(find_run_folders({root / "imb-s1"}, skipped).size(), 1u);
}

TEST(RunFolder, FindRefusesFoldersWithoutRuns) {
  const fs::path root = test::fresh_dir("norun");
  std::vector<fs::path> skipped;
  EXPECT_THROW(find_run_folders({root}, skipped), RunFolderError);
  EXPECT_THROW(find_run_folders({root / "does-not-exist"}, skipped), RunFolderError);
}

TEST(RunFolder, FirstReachIsTheFirstRealEpisodeAtOrAboveTheLevel) {
  // lengths 20·i: for k > 40 the last-40 mean is 20·(k − 19.5); ≥ 500 first at k = 45,
  // after 20·45·46/2 = 20700 real steps (the k ≤ 40 means, 10·(k+1), stay < 500).
  const auto rows = [] {
    const fs::path dir = test::fresh_dir("reach");
    test::write_synthetic_run(dir, {"imb", 1, test::ramp(20, 60), 3});
    return read_run_folder(dir).episodes;
  }();
  const ReachPoint p = first_reach(rows, 500);
  ASSERT_TRUE(p.episode.has_value());
  EXPECT_EQ(*p.episode, 45);
  EXPECT_EQ(*p.real_steps, 20700);
  EXPECT_FALSE(first_reach(rows, 1900).episode.has_value());
  EXPECT_EQ(final_avg40(rows), 20 * (60 - 19.5));
}

}  // namespace
}  // namespace imb
