// The VE ensemble (ve_ensemble.hpp, variant imb-ens): members differ and
// train only on training real transitions, a rollout is cut where the
// members disagree beyond the bound, the calibration recovers a known
// factor, and the ensemble's keys refuse bad values.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <random>
#include <stdexcept>
#include <vector>

#include "tools/train/trainer.hpp"
#include "tests/train/train_test_util.hpp"
#include "tools/train/ve_ensemble.hpp"

namespace {

using namespace imb::train;

TrainConfig small_ensemble_run() {
  TrainConfig c = small_test_run("imb-ens", 5, 25);
  c.ve_train_steps = 20;
  c.sr.ep_min = -100;
  c.sr.ep_max = 100;  // SR ~ 0.6 throughout: simulated episodes from the start
  c.sim_horizon = 30;
  c.max_updates_per_episode = 20;
  c.min_updates_per_episode = 0;
  c.ve_ensemble = 3;
  c.ve_validation_share = 0.2;
  c.final_eval.episodes = 0;
  return c;
}

std::vector<float> params_of(const VirtualEnv& ve) {
  return {ve.net().params(), ve.net().params() + ve.net().param_count()};
}

TEST(Ensemble, MembersDifferAndTrainOnlyOnTrainingRealTransitions) {
  Trainer t(small_ensemble_run());
  const VeEnsemble& e = *t.ve_ensemble();
  ASSERT_EQ(e.size(), 3);
  for (int a = 0; a < e.size(); ++a)
    for (int b = a + 1; b < e.size(); ++b) EXPECT_NE(params_of(e.member(a)), params_of(e.member(b))) << a << " " << b;
  t.run(nullptr);
  ASSERT_GT(t.sim_episodes(), 5) << "test setup: no simulated data that could leak";
  ASSERT_NE(t.ve_validation(), nullptr);
  EXPECT_GT(t.real_buffer().validation_size(), 0u);
  EXPECT_EQ(t.real_buffer().validation_size(), t.ve_validation()->size());  // every held-out one is kept
  for (int m = 0; m < e.size(); ++m) {
    EXPECT_GT(e.member(m).trained_samples(), 0) << m;
    EXPECT_EQ(e.member(m).trained_samples(), e.member(0).trained_samples()) << m;
    EXPECT_EQ(e.member(m).trained_validation_samples(), 0) << m;
    EXPECT_EQ(e.member(m).trained_simulated_samples(), 0) << m;
  }
  for (int a = 0; a < e.size(); ++a)
    for (int b = a + 1; b < e.size(); ++b) EXPECT_NE(params_of(e.member(a)), params_of(e.member(b)));
}

TEST(Ensemble, HeldOutShareFollowsTheHashOfTheRealStep) {
  Trainer t(small_ensemble_run());
  int held = 0;
  const int n = 100000;
  for (int i = 0; i < n; ++i) held += t.held_out(i) ? 1 : 0;
  EXPECT_NEAR(static_cast<double>(held) / n, 0.2, 0.005);
  const Trainer again(small_ensemble_run());  // no rng: the same steps are held out
  for (int i = 0; i < 1000; ++i) EXPECT_EQ(t.held_out(i), again.held_out(i)) << i;
}

// Two members whose predictions differ by a constant 2d on x: their
// disagreement is exactly d everywhere.
VeEnsemble crafted_ensemble(float d) {
  std::mt19937_64 init(1);
  std::vector<std::mt19937_64> more{std::mt19937_64(2)}, batches{std::mt19937_64(3)};
  VeParams p;
  p.delta_scale = {20.0f, 5.0f, 20.0f, 3.0f};
  VeEnsemble e(p, ObsNormaliser(4), init, more, batches);
  for (int m = 0; m < 2; ++m) {
    Mlp& net = e.member(m).net();
    std::fill(net.params(), net.params() + net.param_count(), 0.0f);
  }
  Mlp& second = e.member(1).net();
  second.bias(static_cast<int>(second.layers().size()) - 1)(0) = 2 * d;
  return e;
}

TEST(Ensemble, DisagreementIsTheMembersStdOnTheWorstDimension) {
  const VeEnsemble e = crafted_ensemble(0.25f);
  std::mt19937_64 rng(4);
  const VeEnsemble::Step s = e.step(Obs{0.1, 0.0, 0.02, 0.0}, 0.3, rng);
  EXPECT_DOUBLE_EQ(s.disagreement, 0.25);
}

TEST(Ensemble, ARolloutIsCutWhereDisagreementExceedsTheBound) {
  const VeEnsemble e = crafted_ensemble(0.25f);
  const TrainConfig config;  // the cart-pole's limits
  const auto limits = make_train_plant(config);
  std::mt19937_64 rng(5);
  int stored = 0;
  const auto policy = [](const Obs&) { return 0.0; };
  const auto store = [&](const auto&, double, const auto&, bool) { ++stored; };
  const RolloutEnd cut = roll_out(e, *limits, {}, 50, 0.2, rng, policy, store);
  EXPECT_TRUE(cut.cut);
  EXPECT_EQ(cut.steps, 0);
  EXPECT_EQ(stored, 0);
  const RolloutEnd kept = roll_out(e, *limits, {}, 50, 0.3, rng, policy, store);
  EXPECT_FALSE(kept.cut);
  EXPECT_EQ(kept.steps, 50);
  EXPECT_EQ(stored, 50);
}

TEST(Ensemble, CalibrationReturnsTheKnownFactor) {
  // error = c * u * disagreement with u = (i + 1) / n: 99 % of the
  // transitions have error <= 0.99 c * disagreement, and no smaller factor does.
  const int n = 1000;
  const double c = 3.0;
  constexpr int kObsDim = 4;
  std::vector<std::vector<double>> err(n, std::vector<double>(kObsDim)), dis = err;
  std::mt19937_64 rng(6);
  std::uniform_real_distribution<double> d(0.01, 1.0);
  std::vector<int> order(n);
  for (int i = 0; i < n; ++i) order[i] = i;
  std::shuffle(order.begin(), order.end(), rng);
  for (int i = 0; i < n; ++i)
    for (int k = 0; k < kObsDim; ++k) {
      dis[i][k] = d(rng);
      err[i][k] = (k + 1) * c * (order[i] + 1) / n * dis[i][k];
    }
  const std::vector<float> scale = {1, 2, 4, 8};
  const VeCalibration cal = calibrate_disagreement(err, dis, scale, 5);
  EXPECT_EQ(cal.transitions, n);
  for (int k = 0; k < kObsDim; ++k) {
    EXPECT_NEAR(cal.factor[k], (k + 1) * c * 0.99, 1e-9) << k;
    int within = 0;
    for (int i = 0; i < n; ++i) within += err[i][k] <= cal.factor[k] * dis[i][k] ? 1 : 0;
    EXPECT_EQ(within, 990) << k;
  }
  EXPECT_NEAR(cal.factor_all, 4 * c * 0.99, 1e-9);  // dimension 3 is the worst one
  std::vector<double> e3;
  for (const auto& e : err) e3.push_back(e[3]);
  EXPECT_DOUBLE_EQ(cal.error_p99[3], quantile_at_least(e3, 0.99) / 8);
  EXPECT_DOUBLE_EQ(cal.error_p999[3], quantile_at_least(e3, 0.999) / 8);
}

TEST(Ensemble, QuantileIsTheSmallestValueCoveringTheShare) {
  std::vector<double> v{5, 1, 4, 2, 3};
  EXPECT_EQ(quantile_at_least(v, 0.6), 3);
  EXPECT_EQ(quantile_at_least(v, 1.0), 5);
  EXPECT_EQ(quantile_at_least(v, 0.0), 1);
}

TEST(Ensemble, KeysRefuseOutOfRangeAndNonFiniteValues) {
  const std::pair<const char*, const char*> bad[] = {
      {"ve.ensemble", "0"},          {"ve.ensemble", "17"},         {"ve.ensemble", "2.5"},
      {"ve.validation_share", "-0.1"}, {"ve.validation_share", "0.6"}, {"ve.validation_share", "nan"},
      {"ve.validation_share", "inf"}, {"rollout.max_disagreement", "0"}, {"rollout.max_disagreement", "nan"},
      {"rollout.max_disagreement", "inf"}, {"rollout.max_disagreement", "-1"}};
  for (const auto& [key, value] : bad) {
    TrainConfig c;
    c.variant = "imb-ens";
    bool refused = false;
    try {
      set_config_value(c, key, value);
      const ResolvedConfig r(c);
    } catch (const std::invalid_argument& e) {
      refused = std::string(e.what()).find(key) != std::string::npos;
    }
    EXPECT_TRUE(refused) << key << "=" << value;
  }
  TrainConfig ok;
  ok.variant = "imb-ens";
  set_config_value(ok, "ve.ensemble", "7");
  set_config_value(ok, "ve.validation_share", "0");
  set_config_value(ok, "rollout.max_disagreement", "0.5");
  EXPECT_NO_THROW(ResolvedConfig{ok});
}

}  // namespace
