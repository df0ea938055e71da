// Scenario files: the whole default set loads, and mistakes are refused with
// the file and key named.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iterator>

#include "core/plants/cartpole/profile.hpp"
#include "core/plants/pendulum/profile.hpp"
#include "targets/fault_host/fault_flags.hpp"
#include "targets/fault_host/scenario.hpp"
#include "targets/fault_host/scenario_keys.hpp"

namespace imb::fault {
namespace {

const std::string kDir = IMBRT_SCENARIO_DIR;
const ChannelNames kCartpole = channel_names_of<imbrt::cartpole::Profile>();
const ChannelNames kPendulum = channel_names_of<imbrt::pendulum::Profile>();

Scenario load_cartpole(const std::string& path) { return load_scenario(path, kCartpole); }

std::string write_temp(const std::string& name, const std::string& text) {
  const auto path = std::filesystem::temp_directory_path() / ("imbrt_test_" + name + ".toml");
  std::ofstream(path) << text;
  return path.string();
}

TEST(Scenarios, TheDefaultSetLoadsCompletely) {
  const auto files = load_scenario_set(kDir + "/default_set.toml");
  EXPECT_GE(files.size(), 20u);
  for (const auto& f : files) {
    const Scenario s = load_cartpole(f);
    EXPECT_FALSE(s.name.empty()) << f;
    EXPECT_FALSE(s.description.empty()) << f;
  }
}

TEST(Scenarios, FieldsArriveWhereTheyBelong) {
  const Scenario b = load_cartpole(kDir + "/blackout_025.toml");
  EXPECT_EQ(b.sensor.blackout.first, 100);
  EXPECT_EQ(b.sensor.blackout.length, 25);
  EXPECT_EQ(b.sensor.blackout.every, 200);
  const Scenario ge = load_cartpole(kDir + "/gilbert_elliott.toml");
  EXPECT_TRUE(ge.link.gilbert_elliott);
  EXPECT_DOUBLE_EQ(ge.link.ge_p_bad_to_good, 0.20);
  const Scenario nan = load_cartpole(kDir + "/nan_burst.toml");
  EXPECT_TRUE(nan.sensor.non_finite_channels[2]);
  EXPECT_FALSE(nan.sensor.non_finite_channels[0]);
}

TEST(Scenarios, UnknownKeyIsRefused) {
  const auto path = write_temp("typo", "name = \"t\"\n[sensor.dropout]\nprobabilty = 0.1\n");
  try {
    load_cartpole(path);
    FAIL() << "accepted a typo";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("probabilty"), std::string::npos) << e.what();
  }
}

// The error load_scenario raises for the file at `path`, or "" if it accepted it.
std::string refusal_of_file(const std::string& path) {
  try {
    load_cartpole(path);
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
  EXPECT_EQ(load_cartpole(kDir + "/link_delay_1.toml").link.delay_periods, 1);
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
  const Scenario s = load_cartpole(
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

namespace imb::fault {
namespace {

std::string read_text(const std::string& path) {
  std::ifstream f(path);
  return std::string(std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>());
}

// docs/scenarios.md's key tables are the key table's rows, rendered.
TEST(ScenarioKeys, TheDocsTablesAreTheKeyTable) {
  const std::string doc = read_text(std::string(IMBRT_SOURCE_DIR) + "/docs/scenarios.md");
  for (const char* section : {"sensor", "link", "actuator"}) {
    const std::string open = std::string("<!-- scenario keys: ") + section + " -->\n";
    const std::size_t from = doc.find(open);
    ASSERT_NE(from, std::string::npos) << open;
    const std::size_t to = doc.find("<!-- end of scenario keys -->", from);
    ASSERT_NE(to, std::string::npos) << section;
    EXPECT_EQ(doc.substr(from + open.size(), to - from - open.size()), scenario_key_docs(section))
        << "docs/scenarios.md's [" << section << ".*] table is not the key table's; it should read:\n"
        << scenario_key_docs(section);
  }
}

// The mask of faults a validating runtime can notice is the sensor and link rows' bits;
// every fault bit has a row.
TEST(ScenarioKeys, TheFaultMaskFollowsFromTheRows) {
  EXPECT_EQ(fault_mask("sensor") | fault_mask("link"), kSensorPathFaults);
  EXPECT_EQ(fault_mask("actuator"), static_cast<std::uint32_t>(kActuatorLost));
  std::uint32_t all = 0;
  for (const ScenarioKey& row : scenario_keys()) all |= row.bit;
  for (std::uint32_t bit = 1; bit <= kActuatorLost; bit <<= 1) EXPECT_TRUE(all & bit) << "no row sets bit " << bit;
}

// Every row's table parses, and a key of another row's table is refused in it.
TEST(ScenarioKeys, EveryRowIsParsedAndOnlyItsKeysAreAccepted) {
  for (const ScenarioKey& row : scenario_keys()) {
    const std::string table = "[" + std::string(row.section) + "." + std::string(row.name) + "]\n";
    EXPECT_EQ(refusal("row_" + std::string(row.name), "name = \"t\"\n" + table), "") << table;
    const std::string err = refusal("row_bad_" + std::string(row.name), "name = \"t\"\n" + table + "no_such_key = 1\n");
    EXPECT_NE(err.find(std::string(row.section) + "." + std::string(row.name) + ".no_such_key"), std::string::npos)
        << err;
  }
}

TEST(ScenarioChannels, TheNamedFormSetsTheNamedChannels) {
  const Scenario s = load_scenario(write_temp("named", "name = \"t\"\n[sensor.bias]\nvalue = { theta = 0.05 }\n"
                                                       "[sensor.noise]\nsigma = { x_dot = 0.1, theta_dot = 0.2 }\n"
                                                       "[sensor.stuck]\nchannels = [\"theta\", 0]\n"),
                                   kCartpole);
  EXPECT_EQ(s.sensor.bias_value, (ChannelValues{0, 0, 0.05, 0}));
  EXPECT_EQ(s.sensor.noise_sigma, (ChannelValues{0, 0.1, 0, 0.2}));
  EXPECT_EQ(s.sensor.stuck_channels, (ChannelMask{true, false, true, false}));
  // The committed positional form still loads, as before.
  EXPECT_EQ(load_cartpole(kDir + "/bias.toml").sensor.bias_value, (ChannelValues{0.2, 0.0, 0.03, 0.0}));
}

TEST(ScenarioChannels, VectorsAreSizedAndNamedByThePlant) {
  const std::string four = write_temp("four_for_three", "name = \"t\"\n[sensor.bias]\nvalue = [0, 0, 0.03, 0]\n");
  const std::string what = refusal_of_file(four);
  EXPECT_EQ(what, "") << "four numbers are the cart-pole's four channels";
  std::string err;
  try {
    load_scenario(four, kPendulum);
  } catch (const std::runtime_error& e) {
    err = e.what();
  }
  EXPECT_NE(err.find("imbrt_test_four_for_three.toml"), std::string::npos) << err;
  EXPECT_NE(err.find("sensor.bias.value"), std::string::npos) << err;
  EXPECT_NE(err.find("3 numbers [cos_theta, sin_theta, theta_dot]"), std::string::npos) << err;
  EXPECT_NE(err.find("it has 4"), std::string::npos) << err;
  // A channel the plant does not have, by name.
  const std::string theta = write_temp("no_theta", "name = \"t\"\n[sensor.non_finite]\nchannels = [\"theta\"]\n");
  try {
    load_scenario(theta, kPendulum);
    FAIL() << "the pendulum has no channel theta";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("no channel 'theta'; this plant's channels are cos_theta, sin_theta, theta_dot"),
              std::string::npos)
        << e.what();
  }
  EXPECT_EQ(load_scenario(write_temp("pend_ok", "name = \"t\"\n[sensor.noise]\nsigma = [0.01, 0.01, 0.1]\n"), kPendulum)
                .sensor.noise_sigma.size(),
            3u);
}

TEST(ScenarioChannels, ThePendulumsDefaultSetLoadsForItsChannels) {
  const std::string dir = std::string(IMBRT_SOURCE_DIR) + "/core/plants/pendulum/scenarios";
  const auto files = load_scenario_set(dir + "/default_set.toml");
  EXPECT_GE(files.size(), 20u);
  for (const auto& f : files) {
    const Scenario s = load_scenario(f, kPendulum);
    EXPECT_FALSE(s.description.empty()) << f;
    EXPECT_NO_THROW(require_sized_for(s, kPendulum)) << f;
  }
  // … and not for the cart-pole's: the pendulum's three-number vectors are refused there.
  EXPECT_THROW(load_scenario(dir + "/combined.toml", kCartpole), std::runtime_error);
}

}  // namespace
}  // namespace imb::fault
