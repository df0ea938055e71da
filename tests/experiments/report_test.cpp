// The report's numbers on synthetic runs whose answers the test computes
// itself (brute-force last-40 averages over the lengths it wrote), and the
// files `imb report` writes.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <numeric>
#include <sstream>

#include "tests/experiments/synthetic_run.hpp"
#include "tools/common/text_format.hpp"
#include "tools/experiments/report_commands.hpp"

namespace imb {
namespace {
namespace fs = std::filesystem;
using test::SyntheticRun;

using test::write_and_read_runs;

// Brute force, from the lengths: first 1-based episode whose last-40 mean ≥ level.
std::optional<int> expected_reach(const std::vector<int>& lengths, double level) {
  for (std::size_t k = 0; k < lengths.size(); ++k)
    if (test::last40_average(lengths, k) >= level) return static_cast<int>(k + 1);
  return std::nullopt;
}

double expected_median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.size() % 2 ? v[v.size() / 2] : (v[v.size() / 2 - 1] + v[v.size() / 2]) / 2;
}

double steps_until(const std::vector<int>& lengths, int episode) {
  return std::accumulate(lengths.begin(), lengths.begin() + episode, 0.0);
}

const std::vector<SyntheticRun> kRuns{
    {"imb", 10, test::ramp(20, 100), 4},
    {"imb", 20, test::ramp(10, 100), 0},
    {"imb", 30, test::ramp(40, 100), 1},
    {"ddpg", 10, test::ramp(3, 90), 0},
    {"ddpg", 20, test::ramp(5, 100), 0},
    {"zz-custom", 1, std::vector<int>(50, 700), 0},
    {"aa-custom", 1, std::vector<int>(10, 9), 0},
};

TEST(Report, GroupsVariantsInThePapersOrderThenOthersAlphabetically) {
  const auto stats = aggregate_runs(write_and_read_runs(test::fresh_dir("order"), kRuns));
  ASSERT_EQ(stats.size(), 4u);
  EXPECT_EQ(stats[0].variant, "ddpg");
  EXPECT_EQ(stats[1].variant, "imb");
  EXPECT_EQ(stats[2].variant, "aa-custom");
  EXPECT_EQ(stats[3].variant, "zz-custom");
  EXPECT_EQ(stats[1].seeds, (std::vector<int>{10, 20, 30}));
}

TEST(Report, ReachCountsAndMediansMatchABruteForceComputation) {
  const auto stats = aggregate_runs(write_and_read_runs(test::fresh_dir("reach"), kRuns));
  for (const VariantStats& v : stats) {
    std::vector<const SyntheticRun*> members;
    for (const SyntheticRun& r : kRuns)
      if (r.variant == v.variant) members.push_back(&r);
    ASSERT_EQ(v.levels.size(), kReachLevels.size());
    for (std::size_t li = 0; li < kReachLevels.size(); ++li) {
      const int level = kReachLevels[li];
      std::vector<double> episodes, steps;
      for (const SyntheticRun* r : members)
        if (const auto e = expected_reach(r->real_lengths, level)) {
          episodes.push_back(*e);
          steps.push_back(steps_until(r->real_lengths, *e));
        }
      const LevelStats& l = v.levels[li];
      SCOPED_TRACE(v.variant + " level " + std::to_string(level));
      EXPECT_EQ(l.level, level);
      EXPECT_EQ(l.seeds_reaching, static_cast<int>(episodes.size()));
      ASSERT_EQ(l.median_episodes.has_value(), !episodes.empty());
      if (episodes.empty()) continue;
      EXPECT_DOUBLE_EQ(*l.median_episodes, expected_median(episodes));
      EXPECT_DOUBLE_EQ(*l.median_real_steps, expected_median(steps));
    }
  }
}

TEST(Report, KnownAnswersForRamps) {
  // Worked by hand: ramp slope s, episode k > 40 has last-40 mean s·(k − 19.5),
  // k ≤ 40 has s·(k + 1)/2. Level 500: s=20 → k=45, s=10 → k=70, s=40 → k=24 (k ≤ 40).
  const auto stats = aggregate_runs(write_and_read_runs(test::fresh_dir("known"), kRuns));
  const VariantStats& imb = stats[1];
  EXPECT_EQ(imb.levels[0].seeds_reaching, 3);
  EXPECT_EQ(*imb.levels[0].median_episodes, 45);
  EXPECT_EQ(*imb.levels[0].median_real_steps, 20 * 45 * 46 / 2);
  // Level 1000 within 100 episodes: s=20 → k=70, s=40 → k=45 (k > 40); s=10 needs 120.
  EXPECT_EQ(imb.levels[1].seeds_reaching, 2);
  EXPECT_EQ(*imb.levels[1].median_episodes, (70 + 45) / 2.0);
  // Final last-40 means 80.5·s: 1610, 805, 3220.
  const double finals[] = {1610, 805, 3220};
  const double mean = (finals[0] + finals[1] + finals[2]) / 3;
  double sq = 0;
  for (double f : finals) sq += (f - mean) * (f - mean);
  EXPECT_DOUBLE_EQ(imb.final_mean, mean);
  EXPECT_DOUBLE_EQ(imb.final_std, std::sqrt(sq / 2));
  EXPECT_EQ(stats[3].final_std, 0.0);  // one seed
}

TEST(Report, LearningCurveIsTheMeanAndSpreadOverSeedsPerRealEpisode) {
  const auto stats = aggregate_runs(write_and_read_runs(test::fresh_dir("curve"), kRuns));
  const VariantStats& ddpg = stats[0];  // seeds of 90 and 100 real episodes
  ASSERT_EQ(ddpg.by_episode.size(), 100u);
  for (int i : {1, 17, 40, 41, 90}) {
    const double a = test::last40_average(test::ramp(3, 90), i - 1);
    const double b = test::last40_average(test::ramp(5, 100), i - 1);
    const CurvePoint& p = ddpg.by_episode[i - 1];
    EXPECT_EQ(p.x, i);
    EXPECT_EQ(p.n, 2);
    EXPECT_DOUBLE_EQ(p.mean, (a + b) / 2);
    EXPECT_NEAR(p.stddev, std::abs(a - b) / std::sqrt(2.0), 1e-9);
  }
  const CurvePoint& tail = ddpg.by_episode[95];  // only the 100-episode seed
  EXPECT_EQ(tail.n, 1);
  EXPECT_DOUBLE_EQ(tail.mean, test::last40_average(test::ramp(5, 100), 95));
  // Simulated episodes (imb seed 30 has one after every real one) add no points.
  EXPECT_EQ(stats[1].by_episode.size(), 100u);
}

TEST(Report, RealStepsCurveStopsAtTheShortestRunAndAveragesAllSeeds) {
  const auto stats = aggregate_runs(write_and_read_runs(test::fresh_dir("steps"), kRuns), 7);
  const VariantStats& ddpg = stats[0];
  const auto short_run = test::ramp(3, 90), long_run = test::ramp(5, 100);
  const double shortest = steps_until(short_run, 90);
  ASSERT_EQ(ddpg.by_real_steps.size(), 7u);
  EXPECT_DOUBLE_EQ(ddpg.by_real_steps.back().x, shortest);
  for (const CurvePoint& p : ddpg.by_real_steps) {
    // Each run's value: avg40 of its last real episode finished by x.
    auto value_at = [&](const std::vector<int>& lengths) {
      double v = 0, total = 0;
      for (std::size_t k = 0; k < lengths.size() && (total += lengths[k]) <= p.x; ++k)
        v = test::last40_average(lengths, k);
      return v;
    };
    EXPECT_EQ(p.n, 2);
    EXPECT_DOUBLE_EQ(p.mean, (value_at(short_run) + value_at(long_run)) / 2) << "x = " << p.x;
  }
}

std::vector<std::vector<std::string>> read_csv(const fs::path& file) {
  std::ifstream in(file);
  std::vector<std::vector<std::string>> rows;
  for (std::string line; std::getline(in, line);) {
    std::vector<std::string> fields;
    std::stringstream ss(line);
    for (std::string f; std::getline(ss, f, ',');) fields.push_back(f);
    if (!line.empty() && line.back() == ',') fields.emplace_back();
    rows.push_back(fields);
  }
  return rows;
}

std::string slurp(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// Censoring and shares, by brute force on runs whose answers are known.
TEST(Report, MediansCountNonReachingSeedsAndSharesCountEpisodes) {
  const std::vector<SyntheticRun> runs{
      {"ddpg", 1, std::vector<int>(150, 2000), 0},  // reaches 1900 at episode 1
      {"ddpg", 2, std::vector<int>(150, 10), 0},    // never reaches 500
      {"ddpg", 3, std::vector<int>(150, 10), 0},    // never reaches 500
  };
  const auto stats = aggregate_runs(write_and_read_runs(test::fresh_dir("censor"), runs));
  ASSERT_EQ(stats.size(), 1u);
  const LevelStats& l500 = stats[0].levels[0];
  EXPECT_EQ(l500.seeds_reaching, 1);
  ASSERT_TRUE(l500.median_episodes.has_value());  // over the reaching seed only: 1
  EXPECT_DOUBLE_EQ(*l500.median_episodes, 1.0);
  EXPECT_FALSE(l500.median_all_episodes.has_value());  // the median seed never reached it
  EXPECT_NEAR(l500.episode_fraction, 150.0 / 450.0, 1e-12);
  EXPECT_NEAR(stats[0].mid_mean, (2000.0 + 10.0 + 10.0) / 3.0, 1e-9);  // episodes 101-150 exist
  EXPECT_DOUBLE_EQ(stats[0].mid_min, 10.0);
  EXPECT_EQ(stats[0].max_real_episodes, 150);

  const std::vector<SyntheticRun> two_of_three{
      {"imb", 1, std::vector<int>(100, 2000), 0},
      {"imb", 2, std::vector<int>(100, 2000), 0},
      {"imb", 3, std::vector<int>(100, 10), 0},
  };
  const auto s2 = aggregate_runs(write_and_read_runs(test::fresh_dir("censor2"), two_of_three));
  ASSERT_TRUE(s2[0].levels[3].median_all_episodes.has_value());
  EXPECT_DOUBLE_EQ(*s2[0].levels[3].median_all_episodes, 1.0);
}

TEST(Report, WritesTheTablesAndThePlots) {
  const fs::path root = test::fresh_dir("write");
  const auto runs = write_and_read_runs(root / "sweep", kRuns);
  ReportOptions o;
  o.dirs = {root / "sweep"};
  o.out = root / "out";
  o.command = "imb report test";
  write_report(o);

  const auto csv = read_csv(o.out / "report.csv");
  const auto stats = aggregate_runs(runs);
  ASSERT_EQ(csv.size(), stats.size() + 1);
  ASSERT_EQ(csv[0].size(), 4 + 6 * kReachLevels.size() + 12);
  EXPECT_EQ(csv[0][4], "reach500_seeds");
  for (std::size_t i = 0; i < stats.size(); ++i) {
    EXPECT_EQ(csv[i + 1][0], stats[i].variant);
    EXPECT_EQ(std::stoi(csv[i + 1][1]), static_cast<int>(stats[i].seeds.size()));
    EXPECT_NEAR(std::stod(csv[i + 1][2]), stats[i].final_mean, 1e-3 * std::max(1.0, stats[i].final_mean));
    EXPECT_EQ(std::stoi(csv[i + 1][4]), stats[i].levels[0].seeds_reaching);
  }

  // per_seed.csv: one row per run, reach points from the brute-force computation.
  const auto per_seed = read_csv(o.out / "per_seed.csv");
  ASSERT_EQ(per_seed.size(), runs.size() + 1);
  ASSERT_EQ(per_seed[0][4], "reach500_episode");
  ASSERT_EQ(per_seed[0][5], "reach500_real_steps");
  for (std::size_t i = 0; i < runs.size(); ++i) {
    const auto& row = per_seed[i + 1];
    const SyntheticRun* spec = nullptr;
    for (const SyntheticRun& k : kRuns)
      if (k.variant == row[0] && std::to_string(k.seed) == row[1]) spec = &k;
    ASSERT_NE(spec, nullptr) << row[0] << " " << row[1];
    for (std::size_t l = 0; l < kReachLevels.size(); ++l) {
      const auto reach = expected_reach(spec->real_lengths, kReachLevels[l]);
      EXPECT_EQ(row[4 + 2 * l], reach ? std::to_string(*reach) : "") << row[0] << " " << row[1] << " " << kReachLevels[l];
      EXPECT_EQ(row[5 + 2 * l], reach ? text::fmt("%.0f", steps_until(spec->real_lengths, *reach)) : "");
    }
  }

  const std::string md = slurp(o.out / "report.md");
  EXPECT_NE(md.find("| imb | 3 |"), std::string::npos);
  EXPECT_NE(md.find("| ddpg | 2 |"), std::string::npos);
  EXPECT_NE(md.find("310"), std::string::npos);  // the paper's reference
  EXPECT_NE(md.find("imb report test"), std::string::npos);
  EXPECT_NE(md.find("| imb-s20 | imb | 20 |"), std::string::npos);

  for (const char* png : {"learning_curves.png", "real_steps.png", "learning_curves_by_variant.png"}) {
    const std::string bytes = slurp(o.out / png);
    ASSERT_GT(bytes.size(), 1000u) << png;
    EXPECT_EQ(bytes.substr(1, 3), "PNG") << png;
  }
  EXPECT_TRUE(fs::exists(o.out / "learning_curves.gp"));
  EXPECT_TRUE(fs::exists(o.out / "curve_episode_imb.dat"));
}

TEST(Report, TheTableKeepsAHalfMedian) {
  // Level 500: ramp slope 20 reaches it at episode 45, slope 40 at 24 (KnownAnswersForRamps):
  // the median of two seeds is 34.5, which the table once printed as 34.
  const fs::path root = test::fresh_dir("half_median");
  write_and_read_runs(root / "sweep", {{"imb", 10, test::ramp(20, 100), 0}, {"imb", 20, test::ramp(40, 100), 0}});
  ReportOptions o;
  o.dirs = {root / "sweep"};
  o.out = root / "out";
  write_report(o);
  const std::string md = slurp(o.out / "report.md");
  EXPECT_NE(md.find("| imb | 2 | "), std::string::npos) << md;
  EXPECT_NE(md.find(" 2/2 | 34.5 | "), std::string::npos) << md;
}

TEST(Report, OutDefaultsToTheFirstFolderAndBadFoldersFail) {
  const fs::path root = test::fresh_dir("default_out");
  write_and_read_runs(root, {kRuns[0]});
  ReportOptions o;
  o.dirs = {root};
  o.render = false;
  write_report(o);
  EXPECT_TRUE(fs::exists(root / "report.md"));
  EXPECT_FALSE(fs::exists(root / "learning_curves.png"));

  test::write_text_file(root / "imb-s99" / "episodes.csv", "garbage\n");
  test::write_text_file(root / "imb-s99" / "summary.json", "{}");
  EXPECT_THROW(write_report(o), RunFolderError);
}

}  // namespace
}  // namespace imb
