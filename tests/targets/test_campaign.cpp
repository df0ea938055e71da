// `imb campaign` end to end on the synthetic blob: a small run writes every
// output, counts faults, never lets a non-finite command through, and is
// reproducible.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "tests/targets/synthetic_blob.hpp"
#include "tools/campaign/campaign.hpp"

namespace imb::campaign {
namespace {

namespace fs = std::filesystem;

std::string slurp(const fs::path& p) {
  std::ifstream f(p);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

CampaignOptions small_run(const std::string& tag) {
  const fs::path dir = fs::temp_directory_path() / ("imbrt_campaign_" + tag);
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::string blob = (dir / "synthetic.imb").string();
  write_file(blob, encode_blob(imbrt::test::synthetic_cartpole_blob()));
  CampaignOptions opt;
  opt.blob_path = blob;
  opt.scenario_files = {std::string(IMBRT_SCENARIO_DIR) + "/nan_burst.toml",
                        std::string(IMBRT_SCENARIO_DIR) + "/blackout_100.toml"};
  opt.episodes = 2;
  opt.steps = 400;
  opt.sweep_lengths = {25, 100};
  opt.out_dir = (dir / "out").string();
  opt.command_line = "test";
  return opt;
}

TEST(Campaign, SmallRunWritesEveryOutput) {
  const CampaignOptions opt = small_run("outputs");
  const CampaignResult r = run_campaign(opt);
  write_campaign_outputs(opt, r);
  ASSERT_EQ(r.cells.size(), 2u * 4u);
  for (const auto& c : r.cells) {
    EXPECT_EQ(c.episodes, 2);
    EXPECT_EQ(c.nonfinite_commands, 0) << c.scenario << " " << c.strategy;
    EXPECT_GT(c.injected, 0);
    if (c.strategy == "ve-bridging") {
      EXPECT_EQ(c.detected, c.injected) << c.scenario;
    }
  }
  EXPECT_EQ(r.sweep.size(), 2u * 3u);
  for (const char* f : {"campaign.md", "campaign.csv", "sweep.csv", "blackout.dat", "blackout.gp", "blackout.png"})
    EXPECT_TRUE(fs::exists(fs::path(opt.out_dir) / f)) << f;
  const std::string md = slurp(fs::path(opt.out_dir) / "campaign.md");
  EXPECT_NE(md.find("nan_burst"), std::string::npos);
  EXPECT_NE(md.find("0 (asserted)"), std::string::npos);
}

TEST(Campaign, SameSeedSameTable) {
  const CampaignOptions a = small_run("a"), b = small_run("b");
  const CampaignResult ra = run_campaign(a), rb = run_campaign(b);
  ASSERT_EQ(ra.cells.size(), rb.cells.size());
  for (std::size_t i = 0; i < ra.cells.size(); ++i) {
    EXPECT_EQ(ra.cells[i].survived, rb.cells[i].survived);
    EXPECT_EQ(ra.cells[i].worst_theta, rb.cells[i].worst_theta);
    EXPECT_EQ(ra.cells[i].detected, rb.cells[i].detected);
  }
}

TEST(Campaign, BadInputIsAClearError) {
  CampaignOptions opt = small_run("bad");
  opt.blob_path = opt.out_dir + "/missing.imb";
  EXPECT_THROW(run_campaign(opt), std::runtime_error);
  opt = small_run("bad2");
  std::ofstream(opt.blob_path, std::ios::trunc) << "not a blob";
  EXPECT_THROW(run_campaign(opt), std::runtime_error);
}

TEST(RuntimeOverrides, KeysLandInTheConfig) {
  const fs::path path = fs::temp_directory_path() / "imbrt_runtime_overrides.toml";
  std::ofstream(path) << "bridge_horizon_steps = 30\nstop_after_steps = 20\ntrust_samples = 7\n"
                         "guard_abs = [1.5, 1e6, 0.12, 1e6]\nresidual_abs = [0.03, 0.1, 0.03, 0.1]\n";
  const imbrt::ControlConfig c = load_runtime_overrides(path.string(), imbrt::ControlConfig{});
  EXPECT_EQ(c.failsafe.bridge_horizon_ticks, 30u * c.period_ticks);
  EXPECT_EQ(c.failsafe.stop_horizon_ticks, 50u * c.period_ticks);
  EXPECT_EQ(c.failsafe.trust_samples, 7);
  EXPECT_FLOAT_EQ(c.envelope.guard_abs[2], 0.12f);
  EXPECT_FLOAT_EQ(c.validator.residual_abs[0], 0.03f);
}

TEST(RuntimeOverrides, UnknownKeyIsRefused) {
  const fs::path path = fs::temp_directory_path() / "imbrt_runtime_overrides_bad.toml";
  std::ofstream(path) << "trust_sample = 7\n";
  EXPECT_THROW(load_runtime_overrides(path.string(), imbrt::ControlConfig{}), std::runtime_error);
}

}  // namespace
}  // namespace imb::campaign
