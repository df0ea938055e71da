// The README's "Your own plant" figures are examples/own-plant/results/'s:
// the real episodes and the test of the deployed blob (train_summary.json),
// the campaign claims (campaign.csv) and the firmware's worst |x| (run.md).
#include "tests/docs/markdown_tables.hpp"  // gtest and <regex>, quiet under the sanitizer build

namespace {

using namespace imb::doc_test;

const std::string kResults = kRoot + "/examples/own-plant/results/";

std::string own_plant_section() { return readme_section("## Your own plant"); }

TEST(OwnPlantFigures, TrainingAndTestAreTheRunFoldersSummary) {
  const std::string readme = own_plant_section();
  const std::string summary = slurp(kResults + "train_summary.json");
  EXPECT_EQ(first_match(readme, R"((\d+) real\s+episodes)"), first_match(summary, R"("episodes": (\d+),)"));
  const std::string deployed = first_match(summary, R"re("deployed": "([a-z]+\.imb)")re");
  const std::string eval = summary.substr(summary.find("\"" + deployed + "\": {"));
  EXPECT_EQ(first_match(readme, R"(held (\d+)/\d+ noise-free test episodes)"),
            first_match(eval, R"("balanced": (\d+))"));
  EXPECT_EQ(first_match(readme, R"(held \d+/(\d+) noise-free test episodes)"),
            first_match(eval, R"("episodes": (\d+))"));
}

TEST(OwnPlantFigures, CampaignClaimsAreTheCampaignCsv) {
  const std::string readme = own_plant_section();
  ASSERT_NE(readme.find("VE bridging survived every campaign cell"), std::string::npos);
  ASSERT_NE(readme.find("zero-action: 0 % in every blackout"), std::string::npos);
  int ours = 0, blackouts = 0;
  for (const CsvRow& r : read_csv(kResults + "campaign.csv")) {
    if (r.at("strategy") == "ve-bridging") {
      ++ours;
      EXPECT_EQ(r.at("survived"), r.at("episodes")) << r.at("scenario");
    }
    if (r.at("strategy") == "zero-action" && r.at("scenario").rfind("blackout", 0) == 0) {
      ++blackouts;
      EXPECT_EQ(r.at("survived"), "0") << r.at("scenario");
    }
  }
  EXPECT_GT(ours, 0);
  EXPECT_GT(blackouts, 0);
}

TEST(OwnPlantFigures, FirmwareFigureIsRunMds) {
  EXPECT_EQ(first_match(own_plant_section(), R"(held within (\d+) mm)"),
            first_match(slurp(kResults + "run.md"), R"(worst_abs_x_mm=(\d+))"));
}

}  // namespace
