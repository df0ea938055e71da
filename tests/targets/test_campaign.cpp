// `imb campaign` end to end on the synthetic blob: a small run writes every
// output, counts faults, never lets a non-finite command through, and is
// reproducible; hostile output paths stay paths, outputs appear all together
// or not at all, and the flags refuse what they cannot mean.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "tests/targets/synthetic_blob.hpp"
#include "core/plants/cartpole/runtime.hpp"
#include "tools/campaign/campaign.hpp"
#include "tools/campaign/runtime_overrides.hpp"
#include "tools/common/cli_error.hpp"
#include "tools/common/number_parse.hpp"
#include "tools/imb/commands.hpp"

namespace imb::campaign {
namespace {

namespace fs = std::filesystem;

std::string slurp(const fs::path& p) {
  std::ifstream f(p);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

const char* const kOutputs[] = {"campaign.md", "campaign.csv", "sweep.csv", "blackout.dat", "blackout.gp",
                                "blackout.png"};

// The message of the std::runtime_error fn throws; fails the test if it throws none.
template <class F>
std::string error_of(F fn) {
  try {
    fn();
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  ADD_FAILURE() << "no std::runtime_error thrown";
  return "";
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
  // The synthetic blob's VE is the linearised plant: NaN bursts are detected
  // and bridged by every strategy, and only VE bridging holds the pole through
  // 100-step (2 s) blackouts; holding the last command or zero falls.
  auto survived = [&](const std::string& scenario, const std::string& strategy) {
    for (const auto& c : r.cells)
      if (c.scenario == scenario && c.strategy == strategy) return c.survived;
    ADD_FAILURE() << "no cell " << scenario << "/" << strategy;
    return -1;
  };
  for (const char* s : {"ve-bridging", "hold-last", "zero-action", "no-detection"})
    EXPECT_EQ(survived("nan_burst", s), 2) << s;
  EXPECT_EQ(survived("blackout_100", "ve-bridging"), 2);
  EXPECT_EQ(survived("blackout_100", "hold-last"), 0);
  EXPECT_EQ(survived("blackout_100", "zero-action"), 0);
  for (const char* f : kOutputs)
    EXPECT_TRUE(fs::exists(fs::path(opt.out_dir) / f)) << f;
  const std::string md = slurp(fs::path(opt.out_dir) / "campaign.md");
  EXPECT_NE(md.find("nan_burst"), std::string::npos);
  EXPECT_NE(md.find("0 (asserted)"), std::string::npos);
  const std::string csv = slurp(fs::path(opt.out_dir) / "campaign.csv");
  EXPECT_NE(csv.find("\nblackout_100,ve-bridging,2,2,1.0000,"), std::string::npos) << csv;
  EXPECT_NE(csv.find("\nblackout_100,hold-last,2,0,0.0000,"), std::string::npos) << csv;
}

TEST(Campaign, SameSeedSameTable) {
  const CampaignOptions a = small_run("a"), b = small_run("b");
  const CampaignResult ra = run_campaign(a), rb = run_campaign(b);
  ASSERT_EQ(ra.cells.size(), rb.cells.size());
  for (std::size_t i = 0; i < ra.cells.size(); ++i) {
    EXPECT_EQ(ra.cells[i].survived, rb.cells[i].survived);
    EXPECT_EQ(ra.cells[i].worst, rb.cells[i].worst);
    EXPECT_EQ(ra.cells[i].detected, rb.cells[i].detected);
  }
}

TEST(Campaign, BadInputIsAClearError) {
  CampaignOptions opt = small_run("bad");
  opt.blob_path = opt.out_dir + "/missing.imb";
  const std::string missing = error_of([&] { run_campaign(opt); });
  EXPECT_NE(missing.find(opt.blob_path), std::string::npos) << "the error names the file: " << missing;
  opt = small_run("bad2");
  std::ofstream(opt.blob_path, std::ios::trunc) << "not a blob";
  const std::string refused = error_of([&] { run_campaign(opt); });
  EXPECT_NE(refused.find(opt.blob_path), std::string::npos) << refused;
  EXPECT_NE(refused.find("truncated"), std::string::npos) << "names the reader's check: " << refused;
}

TEST(RuntimeOverrides, KeysLandInTheConfig) {
  const fs::path path = fs::temp_directory_path() / "imbrt_runtime_overrides.toml";
  std::ofstream(path) << "bridge_horizon_steps = 30\nstop_after_steps = 20\ntrust_samples = 7\n"
                         "guard_abs = [1.5, 1e6, 0.12, 1e6]\nresidual_abs = [0.03, 0.1, 0.03, 0.1]\n";
  const imbrt::cartpole::ControlConfig c = load_runtime_overrides<imbrt::cartpole::Profile>(path.string(), imbrt::cartpole::ControlConfig{});
  EXPECT_EQ(c.failsafe.bridge_horizon_ticks, 30u * c.period_ticks);
  EXPECT_EQ(c.failsafe.stop_horizon_ticks, 50u * c.period_ticks);
  EXPECT_EQ(c.failsafe.trust_samples, 7);
  EXPECT_FLOAT_EQ(c.envelope.guard_abs[2], 0.12f);
  EXPECT_FLOAT_EQ(c.validator.residual_abs[0], 0.03f);
}

TEST(RuntimeOverrides, UnknownKeyIsRefused) {
  const fs::path path = fs::temp_directory_path() / "imbrt_runtime_overrides_bad.toml";
  std::ofstream(path) << "trust_sample = 7\n";
  const std::string what = error_of([&] { load_runtime_overrides<imbrt::cartpole::Profile>(path.string(), imbrt::cartpole::ControlConfig{}); });
  EXPECT_NE(what.find("trust_sample"), std::string::npos) << "the key is named: " << what;
  EXPECT_NE(what.find(path.string()), std::string::npos) << "the file is named: " << what;
}


TEST(Campaign, HostileOutPathNeitherRunsAnythingNorBreaksTheOutput) {
  for (const std::string leaf : {"a'; touch X; echo '", "it's"}) {
    CampaignOptions opt = small_run("hostile");
    const fs::path parent = fs::path(opt.out_dir).parent_path();
    opt.out_dir = (parent / "out" / leaf).string();
    const CampaignResult r = run_campaign(opt);
    check_outputs_possible(opt);
    write_campaign_outputs(opt, r);
    for (const char* f : kOutputs) EXPECT_TRUE(fs::exists(fs::path(opt.out_dir) / f)) << leaf << ": " << f;
    EXPECT_GT(fs::file_size(fs::path(opt.out_dir) / "blackout.png"), 1000u) << leaf;
    for (const fs::path& d : {fs::current_path(), parent, parent / "out", fs::path(opt.out_dir)})
      EXPECT_FALSE(fs::exists(d / "X")) << "the path was run as a command, in " << d;
  }
}

// Restores PATH when the test ends, however it ends.
struct PathOverride {
  std::string saved = std::getenv("PATH") ? std::getenv("PATH") : "";
  explicit PathOverride(const std::string& path) { setenv("PATH", path.c_str(), 1); }
  ~PathOverride() { setenv("PATH", saved.c_str(), 1); }
};

TEST(Campaign, FailedPlotLeavesNoOutputBehind) {
  const CampaignOptions opt = small_run("no_plot");
  const CampaignResult r = run_campaign(opt);
  const fs::path bin = fs::path(opt.out_dir).parent_path() / "bin";
  fs::create_directories(bin);
  // Half a PNG under the name the script asks for, then a failure.
  std::ofstream(bin / "gnuplot") << "#!/bin/sh\necho half > \"$(sed -n \"s/^set output '\\(.*\\)'$/\\1/p\" \"$1\")\"\nexit 3\n";
  fs::permissions(bin / "gnuplot", fs::perms::owner_all);
  {
    PathOverride path(bin.string() + ":/usr/bin:/bin");
    EXPECT_THROW(write_campaign_outputs(opt, r), std::runtime_error);
  }
  // The output folder did not exist before: the failed write removes it too.
  EXPECT_FALSE(fs::exists(opt.out_dir)) << "a failed render left " << opt.out_dir;
}

TEST(Campaign, UnwritableOutIsRefusedBeforeTheRun) {
  CampaignOptions opt = small_run("unwritable");
  opt.out_dir = opt.blob_path + "/out";  // under a regular file
  EXPECT_THROW(check_outputs_possible(opt), std::runtime_error);
}

// `imb campaign ARGS…` through the real option parser: "" if it ran (or was
// refused by the command, see exit_code), else the parser's error.
std::string parse_campaign(std::vector<std::string> args, int& exit_code) {
  CLI::App app;
  exit_code = -1;
  register_campaign_commands(app, exit_code);
  args.insert(args.begin(), "campaign");
  std::reverse(args.begin(), args.end());  // CLI11 takes a reversed vector
  try {
    app.parse(args);
  } catch (const CLI::ParseError& e) {
    return e.what();
  }
  return "";
}

TEST(CampaignFlags, OutOfRangeValuesAreRefusedByTheParser) {
  const CampaignOptions opt = small_run("flags");
  const std::vector<std::string> base = {"--blob", opt.blob_path, "--out", opt.out_dir};
  const std::vector<std::vector<std::string>> bad = {
      {"--seed", "18446744073709551616"}, {"--seed", "-1"},          {"--seed", "1.5"},
      {"--seed", "0x10"},                 {"--sweep-lengths", "-5"}, {"--sweep-lengths", "0"},
      {"--sweep-episodes", "-3"},         {"--sweep-episodes", "0"}, {"--episodes", "0"},
      {"--steps", "-1"}};
  for (const auto& flag : bad) {
    std::vector<std::string> args = base;
    args.insert(args.end(), flag.begin(), flag.end());
    int exit_code = 0;
    const std::string err = parse_campaign(args, exit_code);
    EXPECT_FALSE(err.empty()) << flag[0] << " " << flag[1] << " accepted";
    EXPECT_EQ(exit_code, -1) << flag[0] << " " << flag[1] << ": the command ran";
  }
}

TEST(CampaignFlags, StepsTooShortForTheSweepIsRefusedBeforeAnyRun) {
  CampaignOptions opt = small_run("short");
  opt.steps = 150;  // the sweep's blackout (from step 200) would never happen
  try {
    run_campaign(opt);
    FAIL() << "--steps 150 accepted";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("--steps"), std::string::npos) << e.what();
  }
  opt.steps = 399;  // the 100-step blackout would end 1 step before the episode's recovery margin
  EXPECT_THROW(validate_options(opt), std::runtime_error);
  opt.steps = 400;
  EXPECT_NO_THROW(validate_options(opt));
  int exit_code = 0;
  EXPECT_EQ(parse_campaign({"--blob", opt.blob_path, "--out", opt.out_dir, "--steps", "150"}, exit_code), "");
  EXPECT_EQ(exit_code, cli::kExitUsage);
  EXPECT_FALSE(fs::exists(opt.out_dir)) << "refused, yet it created the output folder";
}

TEST(CampaignFlags, UnwritableOutFailsBeforeTheBlobIsEvenRead) {
  const CampaignOptions opt = small_run("out_first");
  int exit_code = -1;
  testing::internal::CaptureStderr();
  const std::string err = parse_campaign(
      {"--blob", opt.blob_path + ".missing", "--out", opt.blob_path + "/out", "--episodes", "1"}, exit_code);
  const std::string printed = testing::internal::GetCapturedStderr();
  ASSERT_EQ(err, "");
  EXPECT_EQ(exit_code, cli::kExitFailure);
  EXPECT_NE(printed.find("output folder"), std::string::npos) << printed;
}

TEST(CampaignFlags, TheSeedGivenIsTheSeedUsed) {
  const CampaignOptions opt = small_run("seed");
  int exit_code = -1;
  const std::string err = parse_campaign(
      {"--blob", opt.blob_path, "--out", opt.out_dir, "--scenario", opt.scenario_files[0], "--episodes", "1",
       "--steps", "310", "--sweep-lengths", "10", "--seed", "18446744073709551615"},
      exit_code);
  ASSERT_EQ(err, "");
  ASSERT_EQ(exit_code, 0);
  const std::string md = slurp(fs::path(opt.out_dir) / "campaign.md");
  EXPECT_NE(md.find("--seed 18446744073709551615 "), std::string::npos) << md.substr(0, 300);
}

// --seed is read by the one numeric parser (tools/common/number_parse.hpp) into a uint64.
TEST(CampaignFlags, SeedIsADecimalUint64) {
  const auto parse_seed = [](const char* text) { return number::parse_integer<std::uint64_t>(text, "--seed"); };
  EXPECT_EQ(parse_seed("0"), 0u);
  EXPECT_EQ(parse_seed("18446744073709551615"), 18446744073709551615ull);
  EXPECT_EQ(parse_seed("42"), 42u);
  EXPECT_EQ(parse_seed("+42"), 42u);  // one leading '+' (docs/cli.md, "Numbers")
  for (const char* bad : {"", "-1", "+-1", "++1", " 1", "1 ", "18446744073709551616", "99999999999999999999999", "1e3"})
    EXPECT_THROW(parse_seed(bad), std::invalid_argument) << "'" << bad << "'";
}

}  // namespace
}  // namespace imb::campaign
