// imb report over any plant: the plant's facts from its task (levels, what
// avg40 averages, words), the runs' plant from config.toml (one plant per
// report), and the checkpoint section: real steps to a mean test return per
// seed and against ddpg's on the same seed.
#include <gtest/gtest.h>

#include <sstream>
#include <string>
#include <vector>

#include "tests/experiments/synthetic_run.hpp"
#include "tools/experiments/report_checkpoints.hpp"
#include "tools/experiments/report_commands.hpp"
#include "tools/experiments/report_plant.hpp"

namespace {

using namespace imb;

TEST(ReportPlant, FactsComeFromThePlantsTask) {
  const ReportPlant cart = report_plant("cartpole");
  EXPECT_EQ(cart.name, "Cart-pole");
  EXPECT_FALSE(cart.measures_return);
  EXPECT_EQ(cart.levels, std::vector<int>(kReachLevels.begin(), kReachLevels.end()));
  EXPECT_TRUE(cart.test_levels.empty());
  EXPECT_EQ(cart.survived, "balanced");
  EXPECT_TRUE(cart.has_position);
  EXPECT_EQ(cart.marks.size(), 2u);
  const ReportPlant pend = report_plant("pendulum");
  EXPECT_EQ(pend.name, "Pendulum");
  EXPECT_TRUE(pend.measures_return);
  EXPECT_EQ(pend.levels, (std::vector<int>{-800, -400, -200}));
  EXPECT_EQ(pend.test_levels, (std::vector<int>{-200}));
  EXPECT_FALSE(pend.has_position);
  EXPECT_FALSE(pend.plot_range);
  EXPECT_THROW(report_plant("acrobot"), std::invalid_argument);
}

TEST(ReportPlant, TheRunsPlantIsConfigTomlsAndOneReportHoldsOnePlant) {
  const auto dir = test::fresh_dir("plant_id");
  test::write_text_file(dir / "a" / "config.toml", "[run]\nvariant = \"ddpg\"\n\n[plant]\nid = \"pendulum\"\nfriction = 0.0\n");
  test::write_text_file(dir / "b" / "config.toml", "# synthetic\n");
  EXPECT_EQ(read_plant_id(dir / "a" / "config.toml"), "pendulum");
  EXPECT_EQ(read_plant_id(dir / "b" / "config.toml"), "cartpole");  // no plant.id: the default plant
  EXPECT_EQ(read_plant_id(dir / "none" / "config.toml"), "cartpole");
  // A run of a plant this imb does not have is the file's fact (exit 1,
  // naming it and the line), not a usage error.
  test::write_text_file(dir / "c" / "config.toml", "[plant]\nid = \"boat\"\n");
  try {
    read_plant_id(dir / "c" / "config.toml");
    FAIL() << "an unregistered plant passed";
  } catch (const RunFolderError& e) {
    EXPECT_STREQ(e.what(), ((dir / "c" / "config.toml").string() +
                            ":2: run is for plant 'boat', which is not registered (known plants: cartpole, pendulum)")
                               .c_str());
  }
  std::vector<RunFolder> runs(2);
  runs[0].dir = dir / "a";
  runs[0].plant_id = "pendulum";
  runs[1].dir = dir / "b";
  runs[1].plant_id = "cartpole";
  try {
    plant_of_runs(runs);
    FAIL() << "runs of two plants must be refused";
  } catch (const RunFolderError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find((dir / "a").string() + " is of pendulum"), std::string::npos) << what;
    EXPECT_NE(what.find((dir / "b").string() + " of cartpole"), std::string::npos) << what;
  }
  runs[1].plant_id = "pendulum";
  EXPECT_EQ(plant_of_runs(runs), "pendulum");
}

TEST(ReportPlant, CheckpointsCsvIsReadStrictly) {
  const auto dir = test::fresh_dir("checkpoints_csv");
  const std::string header = std::string(train::kCheckpointsHeader) + "\n";
  test::write_text_file(dir / "ok.csv", header + "1,200,100,0,-900.5,3,-800\n2,400,100,100,-150,99,-190.25\n");
  const auto rows = read_checkpoints_csv(dir / "ok.csv");
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_EQ(rows[1].real_steps_total, 400);
  EXPECT_EQ(rows[1].best_survived, 100);
  EXPECT_DOUBLE_EQ(rows[1].learner_mean_return, -190.25);
  test::write_text_file(dir / "order.csv", header + "2,400,100,0,-1,0,-1\n2,400,100,0,-1,0,-1\n");
  EXPECT_THROW(
      {
        try {
          read_checkpoints_csv(dir / "order.csv");
        } catch (const RunFolderError& e) {
          EXPECT_NE(std::string(e.what()).find("order.csv:3:"), std::string::npos) << e.what();
          throw;
        }
      },
      RunFolderError);
  test::write_text_file(dir / "header.csv", "real_index,steps\n");
  EXPECT_THROW(read_checkpoints_csv(dir / "header.csv"), RunFolderError);
  test::write_text_file(dir / "number.csv", header + "1,200,100,0,abc,0,-1\n");
  EXPECT_THROW(read_checkpoints_csv(dir / "number.csv"), RunFolderError);
}

// A run whose checkpoint after real episode k (200 steps each) tested the
// given mean returns (best.imb, learner).
RunFolder run_with_checkpoints(const std::string& variant, int seed, const std::vector<double>& best,
                               const std::vector<double>& learner) {
  RunFolder r;
  r.plant_id = "pendulum";
  r.summary.variant = variant;
  r.summary.seed = seed;
  for (std::size_t k = 0; k < best.size(); ++k) {
    CheckpointRow c;
    c.real_index = static_cast<int>(k + 1);
    c.real_steps_total = 200 * c.real_index;
    c.episodes = 100;
    c.best_mean_return = best[k];
    c.learner_mean_return = learner[k];
    r.checkpoints.push_back(c);
    EpisodeRow e;
    e.episode = e.real_index = c.real_index;
    e.steps = 200;
    e.reward = best[k];
    e.avg40_real = best[k];
    e.real_steps_total = c.real_steps_total;
    r.episodes.push_back(e);
  }
  return r;
}

TEST(ReportCheckpoints, RealStepsToTheTestLevelPerSeedAndAgainstTheBaseline) {
  const std::vector<RunFolder> runs{
      // seed 1: ddpg's best.imb at 1200 steps, its learner at 800; the variant's at 400 and 400.
      run_with_checkpoints("ddpg", 1, {-900, -800, -700, -500, -300, -190}, {-900, -500, -300, -199, -150, -150}),
      run_with_checkpoints("imb-x", 1, {-900, -150, -150, -150, -150, -150}, {-900, -180, -250, -150, -150, -150}),
      // seed 2: ddpg never reaches -200 with best.imb (1200 steps run); the variant's learner never does.
      run_with_checkpoints("ddpg", 2, {-900, -800, -700, -500, -300, -250}, {-900, -300, -200, -150, -150, -150}),
      run_with_checkpoints("imb-x", 2, {-900, -800, -190, -150, -150, -150}, {-900, -800, -700, -700, -700, -700})};
  const TestReach ddpg1 = first_test_reach(runs[0].checkpoints, TestedBlob::best, -200);
  EXPECT_EQ(ddpg1.episode, 6);
  EXPECT_EQ(ddpg1.real_steps, 1200);
  EXPECT_EQ(first_test_reach(runs[0].checkpoints, TestedBlob::learner, -200).real_steps, 800);
  EXPECT_FALSE(first_test_reach(runs[2].checkpoints, TestedBlob::best, -200).episode);
  EXPECT_EQ(first_test_reach(runs[2].checkpoints, TestedBlob::learner, -200).real_steps, 600);  // -200 counts

  const ReportPlant plant = report_plant("pendulum");
  ASSERT_TRUE(has_checkpoints(plant, runs));
  std::ostringstream md;
  write_checkpoint_markdown(md, plant, runs);
  const std::string text = md.str();
  EXPECT_NE(text.find("| 1 | 1200 / 800 | 400 / 400 |"), std::string::npos) << text;
  EXPECT_NE(text.find("| 2 | > 1200 / 600 | 600 / > 1200 |"), std::string::npos) << text;
  // best.imb: 400/1200 on seed 1; 600 against a ddpg that never reached it by 1200 on seed 2.
  EXPECT_NE(text.find("| imb-x | best.imb | 0.33 | < 0.50 | 0.42 | 1/2 |"), std::string::npos) << text;
  EXPECT_NE(text.find("| imb-x | learner | 0.50 | — | — | 0/2 |"), std::string::npos) << text;
  EXPECT_NE(text.find("| ddpg | 2 | 1/2 | > 1200 | 2/2 | 700 |"), std::string::npos) << text;

  std::ostringstream csv;
  write_checkpoint_csv(csv, plant, runs);
  EXPECT_NE(csv.str().find("imb-x,1,-200,best.imb,2,400,1200,-150,1200,0.333333,0\n"), std::string::npos) << csv.str();
  EXPECT_NE(csv.str().find("imb-x,2,-200,best.imb,3,600,1200,-150,,0.5,1\n"), std::string::npos) << csv.str();
  EXPECT_NE(csv.str().find("imb-x,2,-200,learner,,,1200,-700,600,,0\n"), std::string::npos) << csv.str();

  // A plant without test levels (the cart-pole's) has no checkpoint section.
  EXPECT_FALSE(has_checkpoints(report_plant("cartpole"), runs));
}

TEST(ReportPlant, AReturnPlantsLevelsAndShareCountReturnsNotLengths) {
  std::vector<RunFolder> runs{run_with_checkpoints("ddpg", 1, {-900, -500, -300, -150}, {-1, -1, -1, -1})};
  const auto stats = aggregate_runs(runs, report_plant("pendulum"));
  ASSERT_EQ(stats.size(), 1u);
  ASSERT_EQ(stats[0].levels.size(), 3u);
  EXPECT_EQ(stats[0].levels[0].level, -800);
  EXPECT_EQ(stats[0].levels[0].seeds_reaching, 1);  // avg40 = the return here: -500 at episode 2
  EXPECT_EQ(stats[0].levels[0].median_episodes, 2);
  EXPECT_DOUBLE_EQ(stats[0].levels[0].episode_fraction, 0.75);  // 3 of 4 returned >= -800
  EXPECT_DOUBLE_EQ(stats[0].levels[2].episode_fraction, 0.25);  // 1 of 4 returned >= -200
  // The stability windows are the last 4/5 and 2/5 of the longest run (101-500 and 301-500 of 500).
  EXPECT_EQ(stats[0].mid_first, 1);
  EXPECT_EQ(stats[0].late_first, 3);
  EXPECT_EQ(stats[0].window_last, 4);
}

}  // namespace
