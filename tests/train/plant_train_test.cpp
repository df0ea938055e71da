// Training and evaluating any registered plant (tools/plants/): dispatch by
// plant_id, the pendulum's survival rule, a deterministic pendulum run whose
// blob is the pendulum's (shapes, period, LQR fallback of the upright
// linearisation), and the noise-free evaluation of a pendulum blob.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "sim/lqr.hpp"
#include "sim/pendulum.hpp"
#include "tests/train/train_test_util.hpp"
#include "tools/blob/blob_codec.hpp"
#include "tools/plants/plant_dispatch.hpp"
#include "tools/train/blob_eval.hpp"
#include "tools/train/train_run.hpp"
#include "tests/support/test_files.hpp"

namespace {

using namespace imb::train;
namespace fs = std::filesystem;
using imb::plant::PendulumParams;
using imb::plant::PendulumState;
using imb::plant::PendulumTask;

TEST(PlantDispatch, VisitsTheRegisteredPlantByIdAndRefusesAnUnknownOneNamingTheKnown) {
  EXPECT_EQ(imb::plants::plant_ids(), (std::vector<std::string>{"cartpole", "pendulum"}));
  EXPECT_EQ(imb::plants::default_plant_id(), "cartpole");
  const auto dim = [](const std::string& id) { return imb::plants::visit_plant(id, []<class P>() { return P::kDim; }); };
  EXPECT_EQ(dim("cartpole"), 4);
  EXPECT_EQ(dim("pendulum"), 3);
  try {
    dim("acrobot");
    FAIL() << "an unknown plant must be refused";
  } catch (const imb::plants::UnknownPlant& e) {
    EXPECT_STREQ(e.what(), "unknown plant 'acrobot' (known plants: cartpole, pendulum)");
  }
  EXPECT_THROW(TrainConfig("acrobot"), std::invalid_argument);
}

// Survival: within 0.2 rad of upright by half the episode, never beyond 0.5 rad after.
bool survives(const std::vector<double>& angles) {
  PendulumParams p;
  PendulumTask::Survival s;
  for (double th : angles) s.on_state(p, PendulumState{th, 0.0});
  return s.survived(p, static_cast<int>(angles.size()) - 1);
}

TEST(PendulumSurvival, HeldOnceUpSurvivesAFallOrALateSwingUpDoesNot) {
  std::vector<double> held(201, 0.1);
  held[0] = 3.0;  // starts hanging down, up from step 1
  EXPECT_TRUE(survives(held));
  std::vector<double> wrapped = held;
  for (double& th : wrapped) th += 4 * std::numbers::pi;  // the angle wraps: the same motion
  EXPECT_TRUE(survives(wrapped));
  std::vector<double> fell = held;
  fell[150] = 0.6;  // leaves the 0.5 rad band once
  EXPECT_FALSE(survives(fell));
  std::vector<double> late(201, 3.0);
  for (std::size_t i = 101; i < late.size(); ++i) late[i] = 0.0;  // up only after half the episode
  EXPECT_FALSE(survives(late));
  EXPECT_FALSE(survives(std::vector<double>(201, 1.0)));  // never up
}

TrainConfig tiny_pendulum(const std::string& variant) {
  TrainConfig c = tiny_test_run("pendulum", variant, 10, 6);
  c.gate.arm_score = -2000;  // arm within so short a run: the gate's paths run too
  c.final_eval.episodes = 2;
  return c;
}

using imb_test::slurp;

struct PendulumRun {
  std::string episodes, gate, final_blob;
};

PendulumRun run_pendulum(const TrainConfig& c) {
  const fs::path dir = fs::temp_directory_path() / ("imb_pendulum_" + c.variant + "_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  RunOptions o;
  o.progress = false;
  o.out_dir = dir;
  run_training(c, o);
  PendulumRun r{slurp(dir / "episodes.csv"), slurp(dir / "gate.csv"), slurp(dir / "final.imb")};
  fs::remove_all(dir);
  return r;
}

TEST(PendulumTraining, ARunIsDeterministicAndExportsThePendulumsBlob) {
  const TrainConfig c = tiny_pendulum("imb-gated-early");
  const PendulumRun a = run_pendulum(c), b = run_pendulum(c);
  EXPECT_EQ(a.episodes, b.episodes);
  EXPECT_EQ(a.gate, b.gate);
  EXPECT_EQ(a.final_blob, b.final_blob);
  // Every real episode is Gymnasium's 200 steps with its (negative) return.
  std::istringstream rows(a.episodes);
  std::string line;
  std::getline(rows, line);
  int real = 0;
  while (std::getline(rows, line)) {
    if (line.find(",real,") == std::string::npos) continue;
    ++real;
    std::vector<std::string> cells;
    std::istringstream cs(line);
    for (std::string cell; std::getline(cs, cell, ',');) cells.push_back(cell);
    EXPECT_EQ(cells.at(3), "200") << line;
    EXPECT_LT(std::stod(cells.at(4)), 0.0) << line;
  }
  EXPECT_EQ(real, 6);

  imb::HostBlob blob;
  ASSERT_EQ(imb::decode_blob(std::vector<std::uint8_t>(a.final_blob.begin(), a.final_blob.end()), blob),
            imbrt::Status::ok);
  EXPECT_EQ(blob.plant_id, "pendulum");
  EXPECT_EQ(blob.control_period_us, 50000u);
  EXPECT_FLOAT_EQ(blob.action_scale, 2.0f);
  ASSERT_NE(blob.find(imb::Role::ve), nullptr);
  EXPECT_EQ(blob.find(imb::Role::ve)->input_dim(), 4);
  // The fallback: the LQR of the upright linearisation on (θ, θ̇), sin θ for θ.
  const PendulumParams p;
  const auto model = imb::plant::linearise<2>(
      [&](const std::array<double, 2>& x, double u) { return PendulumTask::lqr_step(p, x, u); });
  const auto k = imb::plant::lqr_gains<2>(model, {10.0, 1.0}, 1.0);
  EXPECT_TRUE(imb::plant::lqr_stabilises<2>(model, k));
  const imb::HostNetwork* fb = blob.find(imb::Role::fallback);
  ASSERT_NE(fb, nullptr);
  ASSERT_EQ(fb->layers.at(0).weight.size(), 3u);
  EXPECT_EQ(fb->layers[0].weight[0], 0.0f);
  EXPECT_FLOAT_EQ(fb->layers[0].weight[1], static_cast<float>(-k[0]));
  EXPECT_FLOAT_EQ(fb->layers[0].weight[2], static_cast<float>(-k[1]));
}

// The evaluation of a pendulum blob runs Gymnasium's dynamics under the
// logged torques, and each episode's return is Gymnasium's reward summed.
TEST(PendulumEval, TraceIsTheGymnasiumTrajectoryAndReturnsAreItsRewards) {
  const TrainConfig c = tiny_pendulum("ddpg");
  Trainer t(c);
  const auto bytes = imb::encode_blob(make_plant_blob(current_export_inputs_without_ve(t), plant_facts(c)));
  imb::EvalOptions o;
  o.plant = "pendulum";
  o.episodes = 2;
  o.seed = 4;
  o.record_trace = true;
  const imb::EvalResult r = imb::evaluate_blob(bytes, o);
  EXPECT_EQ(r.channels, (std::vector<std::string>{"cos_theta", "sin_theta", "theta_dot"}));
  EXPECT_EQ(r.actuator_column, "torque_nm");
  ASSERT_EQ(r.lengths, (std::vector<int>{200, 200}));
  ASSERT_EQ(r.trace.size(), 400u);
  std::mt19937_64 rng(4);
  imb::plant::Pendulum plant;
  for (int e = 0; e < 2; ++e) {
    plant.reset(rng);
    double ret = 0;
    for (int s = 0; s < 200; ++s) {
      const imb::TraceRow& row = r.trace[static_cast<std::size_t>(e * 200 + s)];
      const auto obs = imb::plant::Pendulum::observe(plant.state());
      for (int k = 0; k < 3; ++k) ASSERT_EQ(row.state[static_cast<std::size_t>(k)], obs[static_cast<std::size_t>(k)]);
      ret += plant.step(row.actuator / 2.0).reward;
    }
    EXPECT_DOUBLE_EQ(r.returns[static_cast<std::size_t>(e)], ret);
  }
  // The other plant's options are refused.
  o.friction = 0.1;
  EXPECT_THROW(imb::evaluate_blob(bytes, o), std::invalid_argument);
}

}  // namespace
