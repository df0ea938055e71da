// The exported blob is what core/ runs: the actor loaded into core's compiled
// CartpoleActor gives the trainer's actions, the VE its predictions, and the
// fallback the LQR action. Other trained shapes are refused.
#include <gtest/gtest.h>

#include <cstddef>
#include <random>
#include <span>

#include "core/blob/blob_reader.hpp"
#include "core/blob/load_network.hpp"
#include "core/plants/cartpole/profile.hpp"
#include "tools/blob/blob_codec.hpp"
#include "tools/train/export_blob.hpp"
#include "tests/train/train_test_util.hpp"
#include "tools/train/trainer.hpp"

namespace {

using namespace imb::train;

TrainConfig short_config() {
  TrainConfig c;
  c.variant = "imb";
  c.seed = 3;
  c.episodes = 8;
  c.learning_starts = 64;
  c.ve_min_transitions = 64;
  c.max_updates_per_episode = 50;
  c.min_updates_per_episode = 0;
  c.ddpg.final_init = 0.5f;  // a clearly state-dependent actor, so the comparison has teeth
  return c;
}

std::vector<std::uint8_t> export_bytes(const Trainer& t) {
  ExportInputs in = current_export_inputs(t);
  in.provenance = "export_test";
  return imb::encode_blob(make_plant_blob(in, plant_facts(t.config())));
}

TEST(Export, CoreActorVeAndFallbackReproduceTheTrainer) {
  // Freshly initialised networks with a wide output init: every weight is
  // exercised and the actor is far from saturation, so a transposed or
  // misplaced weight would show (a trained actor is often saturated).
  Trainer t(short_config());
  const auto bytes = export_bytes(t);
  const auto span = std::as_bytes(std::span<const std::uint8_t>(bytes));
  imbrt::BlobView view;
  ASSERT_EQ(imbrt::parse_blob(span, view), imbrt::Status::ok);
  imbrt::CartpoleActor<float> actor;
  imbrt::CartpoleVe<float> ve;
  imbrt::CartpoleFallback<float> fb;
  ASSERT_EQ(imbrt::load_network(view, imbrt::Role::actor, actor), imbrt::Status::ok);
  ASSERT_EQ(imbrt::load_network(view, imbrt::Role::ve, ve), imbrt::Status::ok);
  ASSERT_EQ(imbrt::load_network(view, imbrt::Role::fallback, fb), imbrt::Status::ok);

  const auto k = imb::plant::lqr_gains(imb::plant::CartPoleParams{});
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  double max_action_diff = 0, spread = 0;
  for (int i = 0; i < 200; ++i) {
    const imb::plant::CartPoleState s{2.0 * u(rng), 2.0 * u(rng), 0.2 * u(rng), 2.0 * u(rng)};
    const std::array<float, 4> in{static_cast<float>(s.x), static_cast<float>(s.x_dot),
                                  static_cast<float>(s.theta), static_cast<float>(s.theta_dot)};
    std::array<float, 1> a{};
    actor.forward(in, a);
    const double mine = t.policy(obs_of(s));
    max_action_diff = std::max(max_action_diff, std::abs(a[0] - mine));
    spread = std::max(spread, std::abs(mine - t.policy({})));

    const double act = u(rng);
    const std::array<float, 5> ve_in{in[0], in[1], in[2], in[3], static_cast<float>(act)};
    std::array<float, 4> next{};
    ve.forward(ve_in, next);
    const auto pred = t.ve()->predict(obs_of(s), act);
    for (int k = 0; k < 4; ++k) EXPECT_NEAR(next[k], pred[k], 1e-4);

    std::array<float, 1> f{};
    fb.forward(in, f);
    const double lqr = -(k[0] * s.x + k[1] * s.x_dot + k[2] * s.theta + k[3] * s.theta_dot);
    EXPECT_NEAR(f[0], lqr, 1e-4 * (1 + std::abs(lqr)));
  }
  EXPECT_LT(max_action_diff, 1e-5);
  EXPECT_GT(spread, 1e-2);  // a constant policy would make the comparison vacuous
  EXPECT_EQ(view.metadata.control_period_us, 20000u);
}

TEST(Export, RefusesShapesCoreIsNotCompiledFor) {
  TrainConfig c = short_config();
  c.ddpg.actor_hidden = {32, 32};
  Trainer t(c);
  ExportInputs in;
  in.actor = &t.agent().actor();
  try {
    make_plant_blob(in, plant_facts(c));
    FAIL() << "export of a 4-32-32-1 actor must be refused";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("4->64->64->1"), std::string::npos) << e.what();
  }
}

}  // namespace
