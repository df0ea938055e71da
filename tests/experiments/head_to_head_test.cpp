// Seed by seed against the baselines, on ramps whose reach points the test
// works out by hand: a run of constant slope s reaches last-40 mean L after
// k episodes with s·(k + 1)/2 ≥ L (k ≤ 40), and has then taken s·k(k + 1)/2
// real steps, so a steeper ramp reaches every level with fewer steps.
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "tests/experiments/synthetic_run.hpp"
#include "tools/experiments/report_head_to_head.hpp"

namespace imb {
namespace {
namespace fs = std::filesystem;
using test::SyntheticRun;

using test::write_and_read_runs;

// Slope s for n episodes, flat at `cap` once reached (a run that never gets higher).
std::vector<int> capped_ramp(int slope, int n, int cap) {
  std::vector<int> v;
  for (int k = 1; k <= n; ++k) v.push_back(std::min(slope * k, cap));
  return v;
}

TEST(HeadToHead, CountsSeedsWithFewerRealStepsPerLevelAgainstEachBaseline) {
  // Seed 1: the variant's ramp (100) is steeper than ddpg's (50) and ddpg-matched's (40): fewer everywhere.
  // Seed 2: the variant (50) equals ddpg (50): never fewer; against ddpg-matched (100), more.
  // Seed 3: ddpg never passes 700, the variant (30) reaches every level: fewer at ≥1000 and up
  //         only where ddpg did not reach; at ≥500 ddpg (capped ramp, slope 100) is faster.
  const auto runs = write_and_read_runs(
      test::fresh_dir("h2h"),
      {{"gated", 1, capped_ramp(100, 120, 2000)},  {"ddpg", 1, capped_ramp(50, 120, 2000)},
       {"ddpg-matched", 1, capped_ramp(40, 120, 2000)},
       {"gated", 2, capped_ramp(50, 120, 2000)},   {"ddpg", 2, capped_ramp(50, 120, 2000)},
       {"ddpg-matched", 2, capped_ramp(100, 120, 2000)},
       {"gated", 3, capped_ramp(30, 200, 2000)},   {"ddpg", 3, capped_ramp(100, 200, 700)}});
  const std::vector<HeadToHead> rows = head_to_head(runs);
  ASSERT_EQ(rows.size(), 2u);  // baselines are not compared with each other
  EXPECT_EQ(rows[0].variant, "gated");
  EXPECT_EQ(rows[0].baseline, "ddpg");
  EXPECT_EQ(rows[0].seeds, (std::vector<int>{1, 2, 3}));
  EXPECT_EQ(rows[0].fewer, (std::vector<int>{1, 2, 2, 2}));
  EXPECT_EQ(rows[0].fewer_at_every_level, 1);
  EXPECT_EQ(rows[1].baseline, "ddpg-matched");
  EXPECT_EQ(rows[1].seeds, (std::vector<int>{1, 2}));
  EXPECT_EQ(rows[1].fewer, (std::vector<int>{1, 1, 1, 1}));
  EXPECT_EQ(rows[1].fewer_at_every_level, 1);

  const std::vector<int> levels(imb::kReachLevels.begin(), imb::kReachLevels.end());
  std::ostringstream md;
  write_head_to_head_markdown(md, rows, levels);
  EXPECT_NE(md.str().find("| gated | ddpg | 1/3 | 2/3 | 2/3 | 2/3 | 1/3 |"), std::string::npos) << md.str();
  std::stringstream in;
  write_head_to_head_csv(in, rows, levels);
  std::string header, first;
  std::getline(in, header);
  std::getline(in, first);
  EXPECT_EQ(header, "variant,baseline,seeds,fewer_real_steps_to_500,fewer_real_steps_to_1000,"
                    "fewer_real_steps_to_1500,fewer_real_steps_to_1900,fewer_at_every_level");
  EXPECT_EQ(first, "gated,ddpg,3,1,2,2,2,1");
}

TEST(HeadToHead, NothingWithoutABaseline) {
  const auto runs = write_and_read_runs(test::fresh_dir("h2h_none"), {{"imb", 1, capped_ramp(50, 60, 2000)}});
  EXPECT_TRUE(head_to_head(runs).empty());
  std::ostringstream md;
  write_head_to_head_markdown(md, {}, {});
  EXPECT_TRUE(md.str().empty());
}

}  // namespace
}  // namespace imb
