// Scenario files: the whole default set loads, and mistakes are refused with
// the file and key named.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "targets/fault_host/scenario.hpp"

namespace imb::fault {
namespace {

const std::string kDir = IMBRT_SCENARIO_DIR;

std::string write_temp(const std::string& name, const std::string& text) {
  const auto path = std::filesystem::temp_directory_path() / ("imbrt_test_" + name + ".toml");
  std::ofstream(path) << text;
  return path.string();
}

TEST(Scenarios, TheDefaultSetLoadsCompletely) {
  const auto files = load_scenario_set(kDir + "/default_set.toml");
  EXPECT_GE(files.size(), 20u);
  for (const auto& f : files) {
    const Scenario s = load_scenario(f);
    EXPECT_FALSE(s.name.empty()) << f;
    EXPECT_FALSE(s.description.empty()) << f;
    EXPECT_EQ(s.steps, 2000) << f;
  }
}

TEST(Scenarios, FieldsArriveWhereTheyBelong) {
  const Scenario b = load_scenario(kDir + "/blackout_025.toml");
  EXPECT_EQ(b.sensor.blackout.first, 100);
  EXPECT_EQ(b.sensor.blackout.length, 25);
  EXPECT_EQ(b.sensor.blackout.every, 200);
  const Scenario ge = load_scenario(kDir + "/gilbert_elliott.toml");
  EXPECT_TRUE(ge.link.gilbert_elliott);
  EXPECT_DOUBLE_EQ(ge.link.ge_p_bad_to_good, 0.20);
  const Scenario nan = load_scenario(kDir + "/nan_burst.toml");
  EXPECT_TRUE(nan.sensor.non_finite_channels[2]);
  EXPECT_FALSE(nan.sensor.non_finite_channels[0]);
}

TEST(Scenarios, UnknownKeyIsRefused) {
  const auto path = write_temp("typo", "name = \"t\"\n[sensor.dropout]\nprobabilty = 0.1\n");
  try {
    load_scenario(path);
    FAIL() << "accepted a typo";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("probabilty"), std::string::npos) << e.what();
  }
}

TEST(Scenarios, OutOfRangeProbabilityIsRefused) {
  EXPECT_THROW(load_scenario(write_temp("range", "[link.loss]\nprobability = 1.5\n")), std::runtime_error);
}

TEST(Scenarios, WindowLongerThanItsPeriodIsRefused) {
  EXPECT_THROW(load_scenario(write_temp("window", "[sensor.blackout]\nlength = 200\nevery = 100\n")),
               std::runtime_error);
}

TEST(Scenarios, MissingFileIsAClearError) {
  EXPECT_THROW(load_scenario("/nonexistent/x.toml"), std::runtime_error);
}

}  // namespace
}  // namespace imb::fault
