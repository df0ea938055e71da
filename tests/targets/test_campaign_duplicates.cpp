// A campaign's rows are keyed by scenario name, strategy and blackout length:
// the same one given twice would be two rows of one key in campaign.csv and
// sweep.csv. Refused before anything runs or is created, the error naming the
// duplicate: a flag value given twice is a usage error (2, the command line
// alone is wrong); two scenario files of one name are refused input files (1,
// it takes opening them to know: docs/cli.md).
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "tests/targets/synthetic_blob.hpp"
#include "tools/campaign/campaign.hpp"
#include "tools/common/cli_error.hpp"
#include "tools/imb/commands.hpp"

namespace imb::campaign {
namespace {

namespace fs = std::filesystem;

const std::string kScenarios = IMBRT_SCENARIO_DIR;

struct Refusal {
  int exit_code = -1;
  std::string error;  // what the command printed on stderr
};

// `imb campaign ARGS… --blob B --out DIR` through the real option parser, in a fresh folder.
Refusal campaign(const std::string& tag, std::vector<std::string> args, fs::path* out_dir = nullptr) {
  const fs::path dir = fs::temp_directory_path() / ("imbrt_campaign_dup_run_" + tag);
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::string blob = (dir / "synthetic.imb").string();
  write_file(blob, encode_blob(imbrt::test::synthetic_cartpole_blob()));
  args.insert(args.end(), {"--blob", blob, "--out", (dir / "out").string(), "--episodes", "1", "--steps", "310",
                           "--sweep-episodes", "1"});
  if (std::find(args.begin(), args.end(), "--sweep-lengths") == args.end())
    args.insert(args.end(), {"--sweep-lengths", "10"});
  if (out_dir != nullptr) *out_dir = dir / "out";
  CLI::App app;
  Refusal r;
  register_campaign_commands(app, r.exit_code);
  args.insert(args.begin(), "campaign");
  std::reverse(args.begin(), args.end());  // CLI11 takes a reversed vector
  testing::internal::CaptureStderr();
  try {
    app.parse(args);
  } catch (const CLI::ParseError& e) {
    r.error = std::string("parser: ") + e.what();
  }
  r.error += testing::internal::GetCapturedStderr();
  return r;
}

bool has(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

TEST(CampaignDuplicates, AStrategyGivenTwiceIsAUsageErrorNamingIt) {
  fs::path out;
  const Refusal r = campaign("strategy", {"--strategy", "ve-bridging", "--strategy", "hold-last", "--strategy",
                                          "ve-bridging", "--scenario", kScenarios + "/nominal.toml"},
                             &out);
  EXPECT_EQ(r.exit_code, cli::kExitUsage) << r.error;
  EXPECT_TRUE(has(r.error, "imb campaign: error: ")) << r.error;
  EXPECT_TRUE(has(r.error, "--strategy ve-bridging")) << r.error;
  EXPECT_FALSE(has(r.error, "hold-last")) << "names the one given once: " << r.error;
  EXPECT_FALSE(fs::exists(out)) << "refused, yet it created the output folder";
}

TEST(CampaignDuplicates, ABlackoutLengthGivenTwiceIsAUsageErrorNamingIt) {
  fs::path out;
  const Refusal r =
      campaign("lengths", {"--sweep-lengths", "10", "10", "10", "--scenario", kScenarios + "/nominal.toml"}, &out);
  EXPECT_EQ(r.exit_code, cli::kExitUsage) << r.error;
  EXPECT_TRUE(has(r.error, "--sweep-lengths")) << r.error;
  EXPECT_TRUE(has(r.error, "10")) << r.error;
  EXPECT_FALSE(fs::exists(out)) << "refused, yet it created the output folder";
  const Refusal apart = campaign("lengths_apart", {"--sweep-lengths", "10", "5", "10"});
  EXPECT_EQ(apart.exit_code, cli::kExitUsage) << "not only next to each other: " << apart.error;
}

TEST(CampaignDuplicates, AScenarioFileGivenTwiceIsAUsageErrorNamingIt) {
  fs::path out;
  const std::string nominal = kScenarios + "/nominal.toml";
  const Refusal r = campaign("same_file", {"--scenario", nominal, "--scenario", nominal}, &out);
  EXPECT_EQ(r.exit_code, cli::kExitUsage) << r.error;
  EXPECT_TRUE(has(r.error, "imb campaign: error: --scenario " + nominal + " is given twice")) << r.error;
  EXPECT_FALSE(fs::exists(out)) << "refused, yet it created the output folder";
}

TEST(CampaignDuplicates, TwoScenarioFilesOfOneNameAreRefusedNamingBoth) {
  const fs::path dir = fs::temp_directory_path() / "imbrt_campaign_dup_two_files";
  fs::create_directories(dir);
  const fs::path copy = dir / "my_nominal.toml";
  fs::copy_file(kScenarios + "/nominal.toml", copy, fs::copy_options::overwrite_existing);
  // A set and a file it lists are two choices on the command line, too.
  for (const std::string& first : {kScenarios + "/nominal.toml", kScenarios + "/default_set.toml"}) {
    fs::path out;
    const Refusal r = campaign("two_files", {"--scenario", first, "--scenario", copy.string()}, &out);
    EXPECT_EQ(r.exit_code, cli::kExitFailure) << first << ": " << r.error;
    EXPECT_TRUE(has(r.error, "imb campaign: error: " + copy.string() + ": ")) << r.error;
    EXPECT_TRUE(has(r.error, "'nominal'")) << r.error;
    EXPECT_TRUE(has(r.error, kScenarios + "/nominal.toml")) << r.error;
    EXPECT_FALSE(fs::exists(out)) << "refused, yet it created the output folder";
  }
}

TEST(CampaignDuplicates, ASetListingTwoScenariosOfOneNameIsARefusedFileNamingIt) {
  const fs::path dir = fs::temp_directory_path() / "imbrt_campaign_dup_set_files";
  fs::create_directories(dir);
  fs::copy_file(kScenarios + "/nominal.toml", dir / "a.toml", fs::copy_options::overwrite_existing);
  fs::copy_file(kScenarios + "/nominal.toml", dir / "b.toml", fs::copy_options::overwrite_existing);
  const fs::path set = dir / "twice_set.toml";
  std::ofstream(set) << "scenarios = [\"a.toml\", \"b.toml\"]\n";
  const Refusal r = campaign("set", {"--scenario", set.string()});
  EXPECT_EQ(r.exit_code, cli::kExitFailure) << r.error;
  EXPECT_TRUE(has(r.error, "imb campaign: error: " + set.string())) << r.error;
  EXPECT_TRUE(has(r.error, "'nominal'")) << r.error;
  // The library call refuses it too (imb hil loads scenarios the same way).
  EXPECT_THROW(load_scenarios({set.string()}, host_plant_channels(), host_plant_default_scenarios()), std::runtime_error);
}

TEST(CampaignDuplicates, TheDefaultSetAndDistinctValuesAreAccepted) {
  std::vector<std::string> names;
  for (const auto& s : load_scenarios({}, host_plant_channels(), host_plant_default_scenarios())) names.push_back(s.name);
  std::sort(names.begin(), names.end());
  EXPECT_EQ(std::adjacent_find(names.begin(), names.end()), names.end()) << "the default set has a duplicate";
  CampaignOptions opt;
  opt.sweep_lengths = {10, 20};
  opt.steps = 1000;
  EXPECT_NO_THROW(validate_options(opt));
}

}  // namespace
}  // namespace imb::campaign
