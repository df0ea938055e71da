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

// The error load_scenario raises for the file at `path`, or "" if it accepted it.
std::string refusal_of_file(const std::string& path) {
  try {
    load_scenario(path);
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "";
}

// The error load_scenario raises for `text`, or "" if it accepted it.
std::string refusal(const std::string& name, const std::string& text) {
  return refusal_of_file(write_temp(name, text));
}

TEST(Scenarios, OutOfRangeProbabilityIsRefused) {
  const std::string what = refusal("range", "[link.loss]\nprobability = 1.5\n");
  EXPECT_NE(what.find("probability"), std::string::npos) << "the key is named: " << what;
  EXPECT_NE(what.find("imbrt_test_range.toml"), std::string::npos) << "the file is named: " << what;
}

TEST(Scenarios, LinkDelayIsReadAndBounded) {
  EXPECT_EQ(load_scenario(kDir + "/link_delay_1.toml").link.delay_periods, 1);
  const std::string what = refusal("delay", "[link.delay]\nperiods = 16\n");
  EXPECT_NE(what.find("periods"), std::string::npos) << what;
  EXPECT_NE(refusal("delay0", "[link.delay]\nperiods = 0\n"), "");
}

TEST(Scenarios, WindowLongerThanItsPeriodIsRefused) {
  const std::string what = refusal("window", "[sensor.blackout]\nlength = 200\nevery = 100\n");
  EXPECT_NE(what.find("sensor.blackout"), std::string::npos) << "the window is named: " << what;
  EXPECT_NE(what.find("imbrt_test_window.toml"), std::string::npos) << "the file is named: " << what;
}

TEST(Scenarios, MissingFileIsAClearError) {
  const std::string what = refusal_of_file("/nonexistent/x.toml");
  EXPECT_NE(what.find("/nonexistent/x.toml"), std::string::npos) << "the file is named: " << what;
}

// Each bad value is refused, and the message names the file and the key.
void expect_refused(const std::string& tag, const std::string& text, const std::string& key) {
  const std::string err = refusal(tag, text);
  ASSERT_FALSE(err.empty()) << "accepted: " << text;
  EXPECT_NE(err.find("imbrt_test_" + tag + ".toml"), std::string::npos) << err;
  EXPECT_NE(err.find(key), std::string::npos) << err;
}

TEST(Scenarios, NonFiniteProbabilitiesAndRatesAreRefused) {
  expect_refused("nan_p", "name = \"t\"\n[sensor.dropout]\nprobability = nan\n", "sensor.dropout.probability");
  expect_refused("nan_rate", "name = \"t\"\n[sensor.burst]\nrate = nan\nlength = 5\n", "sensor.burst.rate");
  expect_refused("nan_link", "name = \"t\"\n[link.loss]\nprobability = nan\n", "link.loss.probability");
  expect_refused("inf_ge", "name = \"t\"\n[link.gilbert_elliott]\nloss_bad = inf\n", "link.gilbert_elliott.loss_bad");
  expect_refused("nan_act", "name = \"t\"\n[actuator.loss]\nprobability = nan\n", "actuator.loss.probability");
}

TEST(Scenarios, NoiseSigmaAndBiasMustBeFiniteAndSane) {
  for (const char* bad : {"nan", "1e300", "-0.1", "inf"}) {
    expect_refused("sigma", std::string("name = \"t\"\n[sensor.noise]\nsigma = [0.01, 0.01, ") + bad + ", 0.01]\n",
                   "sensor.noise.sigma");
  }
  for (const char* bad : {"nan", "1e300", "-inf"}) {
    expect_refused("bias", std::string("name = \"t\"\n[sensor.bias]\nvalue = [0, 0, ") + bad + ", 0]\n",
                   "sensor.bias.value");
  }
  // A negative bias is a bias, not an error.
  EXPECT_EQ(refusal("bias_neg", "name = \"t\"\n[sensor.bias]\nvalue = [-0.2, 0, -0.03, 0]\n"), "");
}

TEST(Scenarios, DriftIsReadWithItsWindowAndRateAndCheckedLikeABias) {
  const Scenario s = load_scenario(
      write_temp("drift", "name = \"d\"\n[sensor.drift]\nfirst = 200\nlength = 250\nrate = [0, 0, 2e-4, 0]\n"));
  EXPECT_EQ(s.sensor.drift.first, 200);
  EXPECT_EQ(s.sensor.drift.length, 250);
  EXPECT_DOUBLE_EQ(s.sensor.drift_rate[2], 2e-4);
  EXPECT_NE(refusal("drift_nan", "name = \"t\"\n[sensor.drift]\nrate = [0, 0, nan, 0]\n").find("sensor.drift.rate"),
            std::string::npos);
  EXPECT_NE(refusal("drift_typo", "name = \"t\"\n[sensor.drift]\nrat = [0, 0, 1, 0]\n").find("rat"),
            std::string::npos);
}

TEST(Scenarios, NameAndDescriptionMustBeStrings) {
  expect_refused("name_int", "name = 5\n", "'name'");
  expect_refused("name_comma", "name = \"a,b|c\"\n", "'name'");
  expect_refused("desc_int", "name = \"t\"\ndescription = 5\n", "'description'");
  expect_refused("kind_int", "name = \"t\"\n[sensor.non_finite]\nkind = 5\n", "sensor.non_finite.kind");
}

TEST(Scenarios, EmptyFileIsRefused) {
  expect_refused("empty", "", "empty");
  expect_refused("comment_only", "# nothing here\n", "empty");
}

TEST(Scenarios, StepsIsNotAScenarioKey) {
  const std::string err = refusal("steps", "name = \"t\"\nsteps = 10\n");
  EXPECT_NE(err.find("'steps'"), std::string::npos) << err;
  EXPECT_NE(err.find("--steps"), std::string::npos) << err;
}

TEST(Scenarios, SyntaxErrorNamesTheLine) {
  const std::string err = refusal("syntax", "name = \"t\"\n[sensor.dropout]\nprobability = = 0.1\n");
  EXPECT_NE(err.find("imbrt_test_syntax.toml: line 3"), std::string::npos) << err;
}

TEST(Scenarios, FractionalIntegerIsRefusedWithItsKey) {
  expect_refused("frac", "name = \"t\"\n[sensor.blackout]\nfirst = 1.5\nlength = 10\n", "sensor.blackout.first");
}

// toml++ 3.3 has undefined behaviour on some non-ASCII input (found by
// tests/fuzz/fuzz_scenario; tools/common/toml_file.hpp): such files are
// refused before toml++ sees them, naming the file and the line.
TEST(Scenarios, NonAsciiIsRefusedBeforeParsing) {
  expect_refused("non_ascii_key", "name = \"t\"\n[actuator\xD2\x95oss]\nprobability = 0.1\n", "line 2: non-ASCII byte 0xD2");
  expect_refused("non_ascii_text", "name = \"t\"\ndescription = \"\"\"\\\n\xC2\xA7\"\"\"\n", "line 3: non-ASCII byte 0xC2");
}

}  // namespace
}  // namespace imb::fault
