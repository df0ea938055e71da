// End to end on the fault-injection target. With stand-in models (LQR actor,
// the plant's own dynamics as VE) the runtime's mechanisms are tested in
// isolation; with the small trained blob under tests/data (when present) the
// same properties are checked on learned networks.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <memory>

#include "core/plants/cartpole/runtime.hpp"
#include "core/control/strategy.hpp"
#include "targets/fault_host/episode.hpp"
#include "targets/fault_host/fault_flags.hpp"
#include "sim/cartpole.hpp"
#include "tests/core/control/stand_in_models.hpp"

namespace imb::fault {
namespace {

using imbrt::cartpole::ControlConfig;
using imbrt::Mode;
using imbrt::Strategy;
using imbrt::Verdict;

ControlConfig config(Strategy s) { return imbrt::apply_strategy(ControlConfig{}, s); }

struct StandIn {
  imbrt::test::LinearPolicy actor = imbrt::test::LinearPolicy::lqr();
  imbrt::test::EulerVe ve;
  EpisodeResult run(const Scenario& sc, const ControlConfig& cfg, std::uint64_t seed,
                    std::vector<TracePoint>* trace = nullptr) const {
    EpisodeOptions opt;
    opt.seed = seed;
    return run_episode_with<plant::CartPole>(actor, ve, actor, cfg, sc, opt, trace);
  }
};

Scenario blackout(int length, int every = 200) {
  Scenario s;
  s.name = "blackout";
  s.sensor.blackout = {100, length, every};
  return s;
}

TEST(Episode, NominalEpisodeSurvivesWithoutAlarms) {
  const EpisodeResult r = StandIn{}.run(Scenario{}, config(Strategy::ve_bridging), 1);
  EXPECT_TRUE(r.survived);
  EXPECT_EQ(r.steps, 2000);
  EXPECT_EQ(r.faults_injected, 0);
  EXPECT_EQ(r.false_alarms, 0);
  EXPECT_EQ(r.health.steps_in_mode[0], 2000u);
}

TEST(Episode, BlackoutWithinTheHorizonIsBridged) {
  std::vector<TracePoint> trace;
  const EpisodeResult r = StandIn{}.run(blackout(25), config(Strategy::ve_bridging), 2, &trace);
  EXPECT_TRUE(r.survived);
  EXPECT_EQ(r.health.fallback_activations, 0u);
  EXPECT_GT(r.health.steps_in_mode[static_cast<int>(Mode::bridging)], 25u * 9);
  EXPECT_EQ(r.faults_detected, r.faults_injected);
  // During the blackout the estimate is the VE's dead reckoning, close to the truth.
  ASSERT_GT(trace.size(), 130u);
  EXPECT_EQ(trace[120].mode, Mode::bridging);
  EXPECT_NEAR(trace[120].estimate[2], trace[120].truth[2], 1e-3);
}

TEST(Episode, BlackoutBeyondTheHorizonHandsOverToTheFallback) {
  ControlConfig cfg = config(Strategy::ve_bridging);
  cfg.failsafe.bridge_horizon_ticks = 10 * cfg.period_ticks;
  const EpisodeResult r = StandIn{}.run(blackout(25), cfg, 3);
  EXPECT_GT(r.health.fallback_activations, 0u);
}

TEST(Episode, NanSensorNeverProducesANanCommand) {
  Scenario s;
  s.sensor.non_finite = {50, 20, 100};
  s.sensor.non_finite_channels = {true, true, true, true};
  for (int i = 0; i < imbrt::kStrategyCount; ++i) {
    const auto strategy = static_cast<Strategy>(i);
    const EpisodeResult r = StandIn{}.run(s, config(strategy), 4);
    EXPECT_EQ(r.nonfinite_commands, 0) << to_string(strategy);
    if (strategy == Strategy::ve_bridging) {
      EXPECT_TRUE(r.survived);
      EXPECT_GT(r.health.verdicts[static_cast<int>(Verdict::non_finite)], 0u);
    }
    if (strategy == Strategy::no_detection) {
      EXPECT_GT(r.health.commands_sanitised, 0u);
    }
  }
}

TEST(Episode, StuckSensorIsDetectedByTheVeResidual) {
  // theta only (so the sample is never bit-identical as a whole), stuck
  // while the pole still moves after the reset.
  Scenario s;
  s.sensor.stuck = {5, 60, 0};
  s.sensor.stuck_channels = {false, false, true, false};
  const EpisodeResult r = StandIn{}.run(s, config(Strategy::ve_bridging), 5);
  EXPECT_GT(r.health.verdicts[static_cast<int>(Verdict::residual)], 0u);
  EXPECT_GT(r.faults_detected, 0);
}

TEST(Episode, LinkFaultsAreAllCounted) {
  Scenario s;
  s.link.bit_flip_probability = 0.1;
  s.link.duplicate_probability = 0.1;
  s.link.reorder_probability = 0.1;
  const EpisodeResult r = StandIn{}.run(s, config(Strategy::ve_bridging), 6);
  EXPECT_TRUE(r.survived);
  EXPECT_GT(r.health.frames_bad, 100u);
  EXPECT_GT(r.health.frames_out_of_order, 100u);
  EXPECT_EQ(r.faults_detected, r.faults_injected);
}

TEST(Episode, LostActuatorCommandsAreDetected) {
  Scenario s;
  s.actuator.loss_probability = 0.2;
  const EpisodeResult r = StandIn{}.run(s, config(Strategy::ve_bridging), 7);
  EXPECT_GT(r.health.commands_unacknowledged, 200u);
  EXPECT_EQ(r.faults_detected, r.faults_injected);
}

TEST(Episode, SameSeedIsBitIdentical) {
  Scenario s;
  s.sensor.dropout_probability = 0.2;
  s.sensor.noise = {0, -1, 0};
  s.sensor.noise_sigma = {0.01, 0.01, 0.002, 0.01};
  std::vector<TracePoint> a, b;
  StandIn{}.run(s, config(Strategy::ve_bridging), 8, &a);
  StandIn{}.run(s, config(Strategy::ve_bridging), 8, &b);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    ASSERT_EQ(a[i].command, b[i].command) << i;
    ASSERT_EQ(a[i].truth, b[i].truth) << i;
  }
}

// --- the small trained blob -------------------------------------------------

const char* kTrainedBlob = IMBRT_TEST_DATA_DIR "/trained_cartpole.imb";

std::unique_ptr<imbrt::CartpoleNetworks<float>> load_trained() {
  std::ifstream in(kTrainedBlob, std::ios::binary);
  if (!in) return nullptr;
  std::vector<char> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  auto nets = std::make_unique<imbrt::CartpoleNetworks<float>>();
  const auto status = imbrt::load_cartpole_networks<float>(
      std::as_bytes(std::span<const char>(bytes.data(), bytes.size())), *nets);
  EXPECT_EQ(status, imbrt::Status::ok) << imbrt::to_string(status);
  return status == imbrt::Status::ok ? std::move(nets) : nullptr;
}

class TrainedBlob : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!std::filesystem::exists(kTrainedBlob)) GTEST_SKIP() << "no " << kTrainedBlob << " yet";
    nets = load_trained();
    ASSERT_NE(nets, nullptr);
    cfg = imbrt::configure_from_blob(config(Strategy::ve_bridging), nets->metadata);
  }
  EpisodeResult run(const Scenario& s, std::uint64_t seed, std::vector<TracePoint>* trace = nullptr) {
    EpisodeOptions opt;
    opt.seed = seed;
    return run_episode<plant::CartPole>(*nets, cfg, s, opt, trace);
  }
  std::unique_ptr<imbrt::CartpoleNetworks<float>> nets;
  ControlConfig cfg;
};

TEST_F(TrainedBlob, NominalEpisodeSurvives) {
  const EpisodeResult r = run(Scenario{}, 11);
  EXPECT_TRUE(r.survived) << "fell at step " << r.steps;
  EXPECT_EQ(r.nonfinite_commands, 0);
}

TEST_F(TrainedBlob, BlackoutWithinTheHorizonSurvivesThroughBridging) {
  const int length = std::min<int>(25, nets->metadata.bridge_horizon_steps);
  ASSERT_GT(length, 0) << "the blob allows no bridging";
  std::vector<TracePoint> trace;
  const EpisodeResult r = run(blackout(length), 12, &trace);
  EXPECT_TRUE(r.survived) << "fell at step " << r.steps;
  EXPECT_GT(r.health.steps_in_mode[static_cast<int>(Mode::bridging)], static_cast<std::uint32_t>(length));
  EXPECT_EQ(trace.at(100 + length / 2).mode, Mode::bridging);
}

TEST_F(TrainedBlob, NanSensorNeverProducesANanCommand) {
  Scenario s;
  s.sensor.non_finite = {50, 10, 100};
  s.sensor.non_finite_channels = {true, false, true, false};
  const EpisodeResult r = run(s, 13);
  EXPECT_EQ(r.nonfinite_commands, 0);
  EXPECT_GT(r.health.verdicts[static_cast<int>(Verdict::non_finite)], 0u);
}

TEST_F(TrainedBlob, StuckSensorIsIsolatedOnItsChannel) {
  // theta only, stuck while the pole still moves after the reset (stuck at
  // rest, a sensor is indistinguishable from a good one). The per-channel
  // isolation (channel_isolation.hpp) blames theta and predicts it, so the
  // other channels keep being measured instead of the sample being refused.
  Scenario s;
  s.sensor.stuck = {5, 60, 0};
  s.sensor.stuck_channels = {false, false, true, false};
  const EpisodeResult r = run(s, 14);
  EXPECT_GT(r.health.channel_isolations, 0u);
  EXPECT_GT(r.health.channel_steps_predicted, 0u);
  EXPECT_TRUE(r.survived) << "fell at step " << r.steps;
}

}  // namespace
}  // namespace imb::fault
