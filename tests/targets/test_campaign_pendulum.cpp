// The generic harness for a second plant: the campaign, the lockstep loop and
// the scenario files, instantiated for Gymnasium's Pendulum-v1
// (core/plants/pendulum/profile.hpp + sim/pendulum.hpp) with a blob built
// here (a zero-torque actor, a VE that predicts no change, a zero fallback),
// on the pendulum's own scenario set (core/plants/pendulum/scenarios/).
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <string>

#include "core/plants/cartpole/profile.hpp"
#include "core/plants/pendulum/profile.hpp"
#include "sim/cartpole.hpp"
#include "sim/pendulum.hpp"
#include "tests/targets/synthetic_blob.hpp"
#include "tools/campaign/campaign_run.hpp"

namespace imb::campaign {
namespace {

namespace fs = std::filesystem;
using Pendulum = imbrt::pendulum::Profile;

const std::string kPendulumScenarios = std::string(IMBRT_SOURCE_DIR) + "/core/plants/pendulum/scenarios";

// Zero torque whatever the state: the pendulum hangs and never gets up.
imb::HostBlob zero_pendulum_blob() {
  using imbrt::test::dense;
  using imbrt::test::unit_normalisation;
  using A = imbrt::Activation;
  constexpr int n = Pendulum::kStateDim;
  imb::HostBlob blob;
  blob.plant_id = Pendulum::kPlantId;
  blob.control_period_us = Pendulum::kControlPeriodUs;
  blob.bridge_horizon_steps = 10;
  blob.provenance = "zero actor (tests/targets/test_campaign_pendulum.cpp)";
  imb::HostNetwork actor, ve, fallback;
  actor.role = imbrt::Role::actor;
  unit_normalisation(actor, n, 1);
  actor.layers = {dense(n, 64, A::relu), dense(64, 64, A::relu), dense(64, 1, A::tanh)};
  ve.role = imbrt::Role::ve;
  ve.residual = true;
  unit_normalisation(ve, n + 1, n);
  ve.layers = {dense(n + 1, 64, A::relu), dense(64, 64, A::relu), dense(64, n, A::identity)};
  fallback.role = imbrt::Role::fallback;
  unit_normalisation(fallback, n, 1);
  fallback.layers = {dense(n, 1, A::identity)};
  blob.networks = {actor, ve, fallback};
  return blob;
}

CampaignOptions pendulum_run(const std::string& tag) {
  const fs::path dir = fs::temp_directory_path() / ("imbrt_pendulum_campaign_" + tag);
  fs::remove_all(dir);
  fs::create_directories(dir);
  CampaignOptions opt;
  opt.blob_path = (dir / "zero.imb").string();
  write_file(opt.blob_path, encode_blob(zero_pendulum_blob()));
  opt.episodes = 2;
  opt.steps = 320;
  opt.sweep_lengths = {5, 10};
  opt.out_dir = (dir / "out").string();
  return opt;
}

TEST(PendulumCampaign, TheGenericCampaignRunsOnThePendulumsOwnScenarios) {
  const CampaignOptions opt = pendulum_run("default");
  const CampaignResult r = run_campaign<Pendulum, plant::Pendulum>(opt, kPendulumScenarios + "/default_set.toml");
  EXPECT_EQ(r.plant.plant_id, "pendulum");
  EXPECT_EQ(r.plant.channels, (fault::ChannelNames{"cos_theta", "sin_theta", "theta_dot"}));
  EXPECT_DOUBLE_EQ(r.plant.period_seconds, 0.05);
  EXPECT_EQ(r.blob.control_period_us, 50000u);
  ASSERT_EQ(r.scenarios.size(), 20u);
  ASSERT_EQ(r.cells.size(), r.scenarios.size() * opt.strategies.size());
  for (const CellStats& c : r.cells) {
    EXPECT_EQ(c.episodes, opt.episodes) << c.scenario;
    // Zero torque never swings up: every episode fails at its end, having
    // taken all its steps without getting up (the monitor's second value).
    EXPECT_EQ(c.survived, 0) << c.scenario << " " << c.strategy;
    ASSERT_EQ(c.worst.size(), 2u);
    EXPECT_EQ(c.worst[0], 0.0) << "never up: no |θ| once up";
    EXPECT_EQ(c.worst[1], opt.steps) << c.scenario;
    EXPECT_EQ(c.mean_steps_to_failure(), opt.steps);
    EXPECT_EQ(c.nonfinite_commands, 0);
  }
  // The scenarios' faults reach the pendulum's channels.
  for (const CellStats& c : r.cells) {
    if (c.scenario != "nominal" && c.scenario != "latency_1" && c.strategy == "ve-bridging") {
      EXPECT_GT(c.injected, 0) << c.scenario;
    }
  }
  const std::string csv = campaign_csv(r);
  EXPECT_NE(csv.find(",mean_steps_to_failure,worst_abs_theta_up,worst_swing_up_steps,faults_injected,"),
            std::string::npos)
      << csv.substr(0, 200);
  ASSERT_EQ(r.sweep.size(), 2u * 3u);
  ASSERT_FALSE(r.plot_trace.empty());
  EXPECT_EQ(r.plot_trace.front().truth.size(), 3u);
  EXPECT_EQ(r.plot_trace.front().estimate.size(), 3u);
}

TEST(PendulumCampaign, IsReproducible) {
  CampaignOptions opt = pendulum_run("repro");
  opt.scenario_files = {kPendulumScenarios + "/combined.toml", kPendulumScenarios + "/bias.toml"};
  opt.sweep_lengths = {5};
  const CampaignResult a = run_campaign<Pendulum, plant::Pendulum>(opt, "");
  const CampaignResult b = run_campaign<Pendulum, plant::Pendulum>(opt, "");
  ASSERT_EQ(a.cells.size(), b.cells.size());
  for (std::size_t i = 0; i < a.cells.size(); ++i) {
    EXPECT_EQ(a.cells[i].injected, b.cells[i].injected);
    EXPECT_EQ(a.cells[i].detected, b.cells[i].detected);
    EXPECT_EQ(a.cells[i].false_alarms, b.cells[i].false_alarms);
    EXPECT_EQ(a.cells[i].worst, b.cells[i].worst);
  }
}

TEST(PendulumCampaign, RefusesACartpoleBlobAndCartpoleScenarios) {
  CampaignOptions opt = pendulum_run("refuse");
  write_file(opt.blob_path, encode_blob(imbrt::test::synthetic_cartpole_blob()));
  opt.scenario_files = {kPendulumScenarios + "/nominal.toml"};
  try {
    run_campaign<Pendulum, plant::Pendulum>(opt, "");
    FAIL() << "a cart-pole blob ran on the pendulum";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("'cartpole'"), std::string::npos) << e.what();
  }
  // The cart-pole's bias (four numbers) is not the pendulum's: the error names the file, the key and the channels.
  opt = pendulum_run("refuse_scenario");
  opt.scenario_files = {std::string(IMBRT_SCENARIO_DIR) + "/bias.toml"};
  try {
    run_campaign<Pendulum, plant::Pendulum>(opt, "");
    FAIL() << "a four-channel bias was read for three channels";
  } catch (const std::runtime_error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("bias.toml"), std::string::npos) << what;
    EXPECT_NE(what.find("sensor.bias.value"), std::string::npos) << what;
    EXPECT_NE(what.find("cos_theta, sin_theta, theta_dot"), std::string::npos) << what;
  }
}

// The pendulum's survival (sim/pendulum.hpp, PendulumMonitor): up, then never fallen.
TEST(PendulumMonitor, SurvivalIsGettingUpAndStayingUp) {
  const plant::StepResult step{0.0, false, false};
  using M = plant::PendulumMonitor;
  {
    M m(plant::PendulumParams{});
    for (int k = 0; k < 10; ++k) EXPECT_FALSE(m.failed(step, {3.0, 0.0}));  // hanging
    EXPECT_FALSE(m.survived()) << "never up";
    EXPECT_EQ(m.worst()[1], 10.0);
  }
  {
    M m(plant::PendulumParams{});
    EXPECT_FALSE(m.failed(step, {1.0, 0.0}));
    EXPECT_FALSE(m.failed(step, {2 * M_PI + 0.1, 0.0}));  // wraps: 0.1 rad from upright
    EXPECT_FALSE(m.failed(step, {0.45, 0.0}));            // a wobble inside the band
    EXPECT_TRUE(m.survived());
    EXPECT_EQ(m.worst()[1], 2.0) << "up at the second step";
    EXPECT_DOUBLE_EQ(m.worst()[0], 0.45);
    EXPECT_TRUE(m.failed(step, {0.6, 0.0})) << "a fall ends the episode";
    EXPECT_FALSE(m.survived());
  }
}

}  // namespace
}  // namespace imb::campaign
