// Runtime-override TOML (docs/runtime.md): every numeric key refuses NaN and
// Inf, integer keys refuse fractions, and the stop horizon keeps its
// documented distance beyond the bridging horizon.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "core/plants/cartpole/runtime.hpp"
#include "tools/campaign/campaign.hpp"
#include "tools/campaign/runtime_overrides.hpp"

namespace imb::campaign {
namespace {

namespace fs = std::filesystem;

const char* const kIntegerKeys[] = {"bridge_horizon_steps", "stop_after_steps", "trust_samples", "settle_steps",
                                    "envelope_debounce", "bridge_debounce", "max_age_us", "frozen_samples"};
const char* const kNumberKeys[] = {"residual_growth", "drift_decay", "actuator_max_delta", "brake_gain"};
const char* const kArrayKeys[] = {"guard_abs", "recovery_abs", "residual_abs", "drift_abs", "max_step", "range_abs"};

std::string write_overrides(const std::string& tag, const std::string& text) {
  const fs::path path = fs::temp_directory_path() / ("imbrt_overrides_" + tag + ".toml");
  std::ofstream(path) << text;
  return path.string();
}

// The error for `text`, or "" if it was accepted.
std::string refusal(const std::string& tag, const std::string& text) {
  try {
    load_runtime_overrides<imbrt::cartpole::Profile>(write_overrides(tag, text), imbrt::cartpole::ControlConfig{});
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "";
}

void expect_refused(const std::string& key, const std::string& text) {
  const std::string err = refusal(key, text);
  ASSERT_FALSE(err.empty()) << "accepted: " << text;
  EXPECT_NE(err.find("imbrt_overrides_" + key + ".toml"), std::string::npos) << err;
  EXPECT_NE(err.find("'" + key + "'"), std::string::npos) << err;
}

TEST(RuntimeOverrides, NonFiniteIsRefusedForEveryNumericKey) {
  for (const char* bad : {"nan", "inf", "-inf"}) {
    for (const char* key : kIntegerKeys) expect_refused(key, std::string(key) + " = " + bad + "\n");
    for (const char* key : kNumberKeys) expect_refused(key, std::string(key) + " = " + bad + "\n");
    for (const char* key : kArrayKeys) expect_refused(key, std::string(key) + " = [1, 1, " + bad + ", 1]\n");
  }
}

TEST(RuntimeOverrides, FractionForAnIntegerKeyIsRefused) {
  for (const char* key : kIntegerKeys) expect_refused(key, std::string(key) + " = 7.7\n");
}

TEST(RuntimeOverrides, HugeArrayValueIsRefused) {
  // 1e300 would become +Inf as a float threshold.
  for (const char* key : kArrayKeys) expect_refused(key, std::string(key) + " = [1, 1, 1e300, 1]\n");
}

TEST(RuntimeOverrides, RaisingTheBridgingHorizonAloneMovesTheStopHorizon) {
  const imbrt::cartpole::ControlConfig base{};
  const std::uint32_t gap = base.failsafe.stop_horizon_ticks - base.failsafe.bridge_horizon_ticks;
  const imbrt::cartpole::ControlConfig c = load_runtime_overrides<imbrt::cartpole::Profile>(write_overrides("bridge_only", "bridge_horizon_steps = 400\n"), base);
  EXPECT_EQ(c.failsafe.bridge_horizon_ticks, 400u * c.period_ticks);
  EXPECT_EQ(c.failsafe.stop_horizon_ticks, c.failsafe.bridge_horizon_ticks + gap);
}

TEST(RuntimeOverrides, StopAfterAloneKeepsTheBridgingHorizon) {
  const imbrt::cartpole::ControlConfig base{};
  const imbrt::cartpole::ControlConfig c = load_runtime_overrides<imbrt::cartpole::Profile>(write_overrides("stop_only", "stop_after_steps = 7\n"), base);
  EXPECT_EQ(c.failsafe.bridge_horizon_ticks, base.failsafe.bridge_horizon_ticks);
  EXPECT_EQ(c.failsafe.stop_horizon_ticks, base.failsafe.bridge_horizon_ticks + 7u * c.period_ticks);
}

TEST(RuntimeOverrides, SyntaxErrorNamesTheLine) {
  const std::string err = refusal("syntax", "trust_samples = 5\nbrake_gain = = 1\n");
  EXPECT_NE(err.find("imbrt_overrides_syntax.toml: line 2"), std::string::npos) << err;
}

TEST(RuntimeOverrides, IntegersInRangeAreAccepted) {
  const imbrt::cartpole::ControlConfig c = load_runtime_overrides<imbrt::cartpole::Profile>(
      write_overrides("ints", "frozen_samples = 6\nmax_age_us = 40000\nbrake_gain = 1\n"), imbrt::cartpole::ControlConfig{});
  EXPECT_EQ(c.validator.frozen_samples, 6);
  EXPECT_EQ(c.validator.max_age_ticks, 40000u);
  EXPECT_FLOAT_EQ(c.brake_gain, 1.0f);
}

}  // namespace
}  // namespace imb::campaign
