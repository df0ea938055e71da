// The README's "A second plant" figures are the committed pendulum results:
// the protocol's checkpoint reach (training-pendulum/checkpoint_reach.csv),
// the campaign against its best baseline (campaign-pendulum/, float and
// Fixed16), the blackout sweep (sweep.csv) and the host-in-the-loop table
// (hil-pendulum/hil-pendulum.csv).

#include "tests/docs/markdown_tables.hpp"  // gtest and <regex>, quiet under the sanitizer build

namespace {

using namespace imb::doc_test;

const std::string kResults = kRoot + "/bench/results/";

std::string pendulum_section() { return readme_section("## A second plant"); }

// Seeds whose `blob` reached the level, and the median real steps over them.
struct Reach {
  int seeds = 0, reached = 0;
  double median_steps = 0;
};
Reach reach_of(const std::string& variant, const std::string& blob) {
  Reach r;
  std::vector<double> steps;
  for (const CsvRow& row : read_csv(kResults + "training-pendulum/checkpoint_reach.csv")) {
    if (row.at("variant") != variant || row.at("blob") != blob) continue;
    ++r.seeds;
    if (!row.at("reach_real_steps").empty()) steps.push_back(std::stod(row.at("reach_real_steps")));
  }
  r.reached = static_cast<int>(steps.size());
  std::sort(steps.begin(), steps.end());
  const std::size_t n = steps.size();
  if (n > 0) r.median_steps = n % 2 ? steps[n / 2] : (steps[n / 2 - 1] + steps[n / 2]) / 2;
  return r;
}

TEST(PendulumFigures, TrainingIsTheCheckpointReach) {
  const std::string readme = pendulum_section();
  ASSERT_FALSE(readme.empty());
  const Reach ours = reach_of("imb-gated-early", "best.imb");
  const Reach ddpg = reach_of("ddpg", "best.imb");
  EXPECT_EQ(first_match(readme, R"(on (\d+/\d+) seeds, with a median)"),
            std::to_string(ours.reached) + "/" + std::to_string(ours.seeds));
  EXPECT_EQ(first_match(readme, R"(a median of (\d+) real steps)"), std::to_string(static_cast<int>(ours.median_steps)));
  EXPECT_EQ(first_match(readme, R"(`ddpg` reached it\s+on (\d+/\d+) seeds)"),
            std::to_string(ddpg.reached) + "/" + std::to_string(ddpg.seeds));
}

// ve-bridging at or above the best baseline (hold-last, zero-action,
// no-detection) minus one point, counted over the scenarios.
std::pair<int, int> at_or_above_best(const std::string& csv) {
  std::map<std::string, std::map<std::string, double>> cells;
  for (const CsvRow& r : read_csv(csv)) cells[r.at("scenario")][r.at("strategy")] = std::stod(r.at("survival"));
  int ok = 0;
  for (auto& [scenario, by] : cells) {
    const double best = std::max({by.at("hold-last"), by.at("zero-action"), by.at("no-detection")});
    if (by.at("ve-bridging") >= best - 0.01) ++ok;
  }
  return {ok, static_cast<int>(cells.size())};
}

TEST(PendulumFigures, CampaignIsTheCampaignCsvs) {
  const std::string readme = pendulum_section();
  const auto [ok, n] = at_or_above_best(kResults + "campaign-pendulum/campaign.csv");
  const auto fixed = at_or_above_best(kResults + "campaign-pendulum/fixed16/campaign.csv");
  EXPECT_EQ(first_match(readme, R"(baseline in (\d+ of \d+) scenarios, float and Fixed16)"),
            std::to_string(ok) + " of " + std::to_string(n));
  EXPECT_EQ(fixed, std::make_pair(ok, n)) << "the README quotes one count for both";
}

// The longest swept blackout every shorter one included survived in full.
int longest_held(const std::string& variant) {
  int held = 0;
  for (const CsvRow& r : read_csv(kResults + "campaign-pendulum/sweep.csv")) {
    if (r.at("variant") != variant) continue;
    if (r.at("survived") != r.at("episodes")) break;
    held = std::stoi(r.at("blackout_steps"));
  }
  return held;
}

TEST(PendulumFigures, BlackoutIsTheSweep) {
  const std::string readme = pendulum_section();
  EXPECT_EQ(first_match(readme, R"(VE bridging holds (\d+) steps)"), std::to_string(longest_held("ve-bridging")));
  EXPECT_EQ(first_match(readme, R"(hold-last (\d+) \()"), std::to_string(longest_held("hold-last")));
}

TEST(PendulumFigures, HostInTheLoopIsTheHilTable) {
  const std::string readme = pendulum_section();
  std::map<std::string, std::pair<int, int>> by_board;  // survived, episodes
  for (const CsvRow& r : read_csv(kResults + "hil-pendulum/hil-pendulum.csv")) {
    by_board[r.at("cpu")].first += std::stoi(r.at("survived"));
    by_board[r.at("cpu")].second += std::stoi(r.at("episodes"));
  }
  for (const auto& [cpu, counts] : by_board) {
    EXPECT_EQ(first_match(readme, R"((\d+/\d+)(?: episodes survived)? on the )" + cpu),
              std::to_string(counts.first) + "/" + std::to_string(counts.second));
  }
  ASSERT_EQ(by_board.size(), 2u);
}

}  // namespace
