// Issue 22's bias goal on the committed trained blob (float) and its Fixed16
// twin, through the campaign (the one lockstep loop): a θ step bias of 3° or
// an x bias of 0.3 m held for 5 s from near rest. VE bridging with per-channel
// isolation survived every such episode (bench/results/campaign-faults,
// 100 episodes a cell); without isolation it lost every θ episode (the
// residual check refused the biased samples, the horizon ran out, the
// fallback dropped the pole). Over 20 seeds at least 19 must survive: one
// episode of margin below what was measured, far above what failed.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "tools/campaign/campaign.hpp"

namespace imb::campaign {
namespace {

const std::string kFloatBlob = std::string(IMBRT_TEST_DATA_DIR) + "/trained_cartpole.imb";
const std::string kFixedBlob =
    std::string(IMBRT_SOURCE_DIR) + "/bench/results/campaign/fixed16/trained_cartpole_fixed16.imb";
const std::string kFaults = std::string(IMBRT_SOURCE_DIR) + "/targets/fault_host/scenarios/faults/";
constexpr int kEpisodes = 20;
constexpr int kAtLeast = 19;

CampaignResult bias_run(const std::string& blob) {
  CampaignOptions opt;
  opt.blob_path = blob;
  opt.scenario_files = {kFaults + "bias_theta_3deg_5s.toml", kFaults + "bias_x_0p3m_5s.toml"};
  opt.strategies = {imbrt::Strategy::ve_bridging};
  opt.episodes = kEpisodes;
  opt.steps = 1000;  // the bias from step 200 to 450, then 550 steps after it is gone
  opt.seed = 7;      // not the tables' seed: other fault patterns and resets than those measured
  opt.sweep_lengths = {10};
  opt.sweep_episodes = 1;
  return run_campaign(opt);
}

void expect_bias_survived(const std::string& blob) {
  if (!std::filesystem::exists(blob)) GTEST_SKIP() << "no " << blob;
  const CampaignResult r = bias_run(blob);
  ASSERT_EQ(r.cells.size(), 2u);
  for (const CellStats& c : r.cells) {
    EXPECT_EQ(c.episodes, kEpisodes);
    EXPECT_GE(c.survived, kAtLeast) << c.scenario << " (" << r.blob.number_type << ")";
    EXPECT_EQ(c.nonfinite_commands, 0) << c.scenario;
  }
}

TEST(BiasCampaign, ThreeDegreesOrThirtyCentimetresForFiveSecondsSurviveFloat) { expect_bias_survived(kFloatBlob); }

TEST(BiasCampaign, ThreeDegreesOrThirtyCentimetresForFiveSecondsSurviveFixed16) {
  expect_bias_survived(kFixedBlob);
}

}  // namespace
}  // namespace imb::campaign
