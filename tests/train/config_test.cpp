// Configuration: --set parsing, clear errors, TOML round trip of every key.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <utility>

#include "tools/train/train_config.hpp"

namespace {

using namespace imb::train;

TEST(Config, SetOverridesTypedValues) {
  TrainConfig c;
  set_config_value(c, "ddpg.batch", "128");
  set_config_value(c, "ddpg.actor_hidden", "[32, 16]");
  set_config_value(c, "noise.kind", "ou");
  set_config_value(c, "obs.scale", "1,2,3,4");
  set_config_value(c, "run.record_wall_time", "false");
  EXPECT_EQ(c.batch, 128);
  EXPECT_EQ(c.ddpg.actor_hidden, (std::vector<int>{32, 16}));
  EXPECT_EQ(c.noise.kind, NoiseKind::ou);
  EXPECT_EQ(c.obs_scale[3], 4.0f);
  EXPECT_FALSE(c.record_wall_time);
}

// The std::invalid_argument message fn throws; fails the test if it throws none.
template <class F>
std::string refusal(F fn) {
  try {
    fn();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  ADD_FAILURE() << "accepted";
  return "";
}

// A clear error names what it refuses: the key, and for a bad value the value.
TEST(Config, BadKeysAndValuesAreClearErrors) {
  TrainConfig c;
  const std::pair<std::string, std::string> bad[] = {
      {"ddpg.bach", "1"}, {"ddpg.batch", "12x"}, {"obs.scale", "1,2"}, {"run.record_wall_time", "maybe"}};
  for (const auto& [key, value] : bad) {
    const std::string what = refusal([&] { set_config_value(c, key, value); });
    EXPECT_NE(what.find(key), std::string::npos) << key << "=" << value << ": " << what;
    if (key != "ddpg.bach") {
      EXPECT_NE(what.find(value), std::string::npos) << key << "=" << value << ": " << what;
    }
  }
  c.variant = "td3";
  const std::string what = refusal([&] { validate_config(c); });
  EXPECT_NE(what.find("td3"), std::string::npos) << what;
}

TEST(Config, ResolvedTomlRoundTripsEveryKey) {
  TrainConfig a;
  set_config_value(a, "ddpg.gamma", "0.97");
  set_config_value(a, "sim.horizon", "77");
  set_config_value(a, "ve.delta_scale", "[1.5, 2, 3, 4.25]");
  const auto file = std::filesystem::temp_directory_path() / "imb_train_cfg.toml";
  {
    std::ofstream f(file);
    f << config_to_toml(a);
  }
  TrainConfig b;
  load_config_file(b, file.string());
  EXPECT_EQ(config_to_toml(a), config_to_toml(b));
  EXPECT_EQ(b.sim_horizon, 77);
  EXPECT_FLOAT_EQ(b.ve.delta_scale[3], 4.25f);
  const std::string text = config_to_toml(a);
  for (const auto& k : config_keys()) {
    const std::string leaf = k.substr(k.find('.') + 1);
    EXPECT_NE(text.find("\n" + leaf + " = "), std::string::npos) << k;
  }
  std::filesystem::remove(file);
}

TEST(Config, FileErrorsNameTheFile) {
  const auto file = std::filesystem::temp_directory_path() / "imb_train_bad.toml";
  {
    std::ofstream f(file);
    f << "[ddpg]\nbatch = \"many\"\n";
  }
  TrainConfig c;
  try {
    load_config_file(c, file.string());
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("imb_train_bad.toml"), std::string::npos);
  }
  std::filesystem::remove(file);
}

// toml++ 3.3 has undefined behaviour on some non-ASCII input (found by
// tests/fuzz/fuzz_train_config): the file is refused before toml++ sees it.
TEST(Config, NonAsciiConfigFileIsRefusedNamingTheLine) {
  const auto file = std::filesystem::temp_directory_path() / "imb_train_non_ascii.toml";
  std::ofstream(file) << "[ddpg]\nbatch = 64\n[actuator\xD2\x95oss]\n";
  TrainConfig c;
  try {
    load_config_file(c, file.string());
    ADD_FAILURE() << "accepted";
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find("imb_train_non_ascii.toml line 3: non-ASCII byte 0xD2"), std::string::npos)
        << e.what();
  }
  std::filesystem::remove(file);
}

// A bridging horizon the blob reader would refuse must not wait for the
// export at the end of a run (docs/blob-format.md, metadata ranges).
TEST(Config, BridgeHorizonIsLimitedToTheBlobRange) {
  TrainConfig c;
  c.bridge_horizon_steps = 1000;
  EXPECT_NO_THROW(validate_config(c));
  c.bridge_horizon_steps = 1001;
  EXPECT_NE(refusal([&] { validate_config(c); }).find("export.bridge_horizon_steps"), std::string::npos);
}

}  // namespace

namespace {

// A file value is read as its TOML type, not through text: the error names
// the file, the line and the key.
TEST(Config, FileValuesAreTypedAndErrorsNameFileLineAndKey) {
  const auto file = std::filesystem::temp_directory_path() / "imb_train_typed.toml";
  const std::pair<std::string, std::string> bad[] = {
      {"[ddpg]\nbatch = 1.5\n", "imb_train_typed.toml:2: ddpg.batch: expected an integer"},
      {"[run]\n\nseed = \"10\"\n", "imb_train_typed.toml:3: run.seed: expected an integer"},
      {"[ddpg]\nactor_hidden = [64, 0]\n", "imb_train_typed.toml:2: ddpg.actor_hidden: expected a non-empty list"},
      {"[obs]\nscale = [1, 2, 3]\n", "imb_train_typed.toml:2: obs.scale: expected a list of 4 numbers"},
      {"[noise]\nkind = \"pink\"\n", "imb_train_typed.toml:2: noise.kind: expected none, gaussian or ou"},
      {"[run]\nrecord_wall_time = 1\n", "imb_train_typed.toml:2: run.record_wall_time: expected true or false"},
      {"[ddpg]\n\n\nbach = 1\n", "imb_train_typed.toml:4: unknown config key 'ddpg.bach'"},
  };
  for (const auto& [text, want] : bad) {
    std::ofstream(file) << text;
    TrainConfig c;
    const std::string what = refusal([&] { load_config_file(c, file.string()); });
    EXPECT_NE(what.find(want), std::string::npos) << text << "-> " << what;
  }
  std::ofstream(file) << "[plant]\nfriction = 0\n[obs]\nscale = [1, 2.5, 3, 4]\n";  // integers where numbers go
  TrainConfig c;
  load_config_file(c, file.string());
  EXPECT_EQ(c.plant.friction, 0.0);
  EXPECT_EQ(c.obs_scale[1], 2.5f);
  std::filesystem::remove(file);
}

// Resolved once: the variant's switches are in the value the trainer gets.
TEST(Config, ResolvedConfigCarriesTheVariant) {
  TrainConfig c;
  c.variant = "mb-const";
  const ResolvedConfig r(c);
  EXPECT_TRUE(r.variant().ve);
  EXPECT_EQ(r.config().sr.kind, SrKind::constant);
  EXPECT_FALSE(r.config().pt.enabled);
  c.variant = "td3";
  EXPECT_NE(refusal([&] { ResolvedConfig{c}; }).find("td3"), std::string::npos);
}

}  // namespace

namespace {

// TD3 and the per-real-step budget are options for every variant: the key
// wins over the variant table, "variant" keeps the table's choice.
TEST(Config, Td3AndThePerRealStepBudgetSwitchOnOrOffForAnyVariant) {
  TrainConfig c;
  c.variant = "ddpg";
  EXPECT_FALSE(ResolvedConfig(c).variant().td3);
  set_config_value(c, "td3.enabled", "true");
  set_config_value(c, "budget.per_real_step", "true");
  EXPECT_TRUE(ResolvedConfig(c).variant().td3);
  EXPECT_TRUE(ResolvedConfig(c).variant().per_real_step);
  c.variant = "gated-mbpo";  // runs both by default
  set_config_value(c, "td3.enabled", "false");
  set_config_value(c, "budget.per_real_step", "variant");
  EXPECT_FALSE(ResolvedConfig(c).variant().td3);
  EXPECT_TRUE(ResolvedConfig(c).variant().per_real_step);
  EXPECT_NE(refusal([&] { set_config_value(c, "td3.enabled", "maybe"); }).find("td3.enabled"), std::string::npos);

  const auto file = std::filesystem::temp_directory_path() / "imb_train_switch.toml";
  std::ofstream(file) << "[td3]\nenabled = true\n[budget]\nper_real_step = \"variant\"\n";
  TrainConfig f;
  load_config_file(f, file.string());
  EXPECT_EQ(f.td3.enabled, VariantSwitch::on);
  EXPECT_EQ(f.budget.per_real_step, VariantSwitch::by_variant);
  std::ofstream(file) << "[td3]\n\nenabled = \"yes\"\n";
  EXPECT_NE(refusal([&] { load_config_file(f, file.string()); }).find("imb_train_switch.toml:3: td3.enabled"),
            std::string::npos);
  std::filesystem::remove(file);
}

}  // namespace

namespace {

TEST(Config, ImbGatedEarlyIsImbGatedWithTheErrorGatedSr) {
  TrainConfig c;
  c.variant = "imb-gated-early";
  const ResolvedConfig early(c);
  EXPECT_TRUE(early.config().sr.error_gated);
  EXPECT_TRUE(early.variant().gate && early.variant().seb && early.variant().pt);
  c.variant = "imb-gated";
  EXPECT_FALSE(ResolvedConfig(c).config().sr.error_gated);
  set_config_value(c, "sr.error_gated", "true");
  EXPECT_TRUE(ResolvedConfig(c).config().sr.error_gated);
  c.variant = "imb-gated-early";
  set_config_value(c, "sr.error_gated", "false");
  EXPECT_FALSE(ResolvedConfig(c).config().sr.error_gated);
}

}  // namespace
