// Trainer behaviour: SEB isolation (the VE never trains on a simulated
// transition), PT inside the loop, determinism, and a short run that must
// clearly beat a random policy.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>

#include "tools/train/run_output.hpp"
#include "tools/train/train_run.hpp"
#include "tools/train/trainer.hpp"
#include "tests/train/train_test_util.hpp"

namespace {

using namespace imb::train;

// Many simulated episodes early: SR eq. (8) moved to the first episodes.
TrainConfig sim_heavy(const std::string& variant) {
  TrainConfig c = small_test_run(variant, 5, 25);
  c.ve_train_steps = 20;
  c.sr.ep_min = -100;
  c.sr.ep_max = 100;  // SR ~ psi = 0.6 throughout
  c.sr.constant = 0.6;
  c.sim_horizon = 30;
  c.max_updates_per_episode = 20;
  c.min_updates_per_episode = 0;
  return c;
}

TEST(Seb, VeNeverTrainsOnSimulatedTransitionsButTheAgentDoes) {
  Trainer t(sim_heavy("mb-var-seb"));
  t.run(nullptr);
  ASSERT_GT(t.sim_episodes(), 5);
  ASSERT_NE(t.seb(), nullptr);
  EXPECT_GT(t.seb()->size(), 0u);
  EXPECT_EQ(t.real_buffer().simulated_count(), 0);  // simulated data went to the SEB only
  EXPECT_GT(t.ve()->trained_samples(), 0);
  EXPECT_EQ(t.ve()->trained_simulated_samples(), 0);
  EXPECT_GT(t.agent_simulated_samples(), 0);  // actor/critic batches do mix the SEB in
}

TEST(Seb, WithoutItTheVeDoesSeeSimulatedData) {
  // The instrument can fail: without a SEB (mb-var) the VE trains on its own output.
  Trainer t(sim_heavy("mb-var"));
  t.run(nullptr);
  ASSERT_GT(t.sim_episodes(), 5);
  EXPECT_EQ(t.seb(), nullptr);
  EXPECT_GT(t.real_buffer().simulated_count(), 0);
  EXPECT_GT(t.ve()->trained_simulated_samples(), 0);
}

TEST(Pt, SwitchesToTheVeAndReturnsExactlyAsDocumented) {
  TrainConfig c = sim_heavy("imb");
  c.episodes = 60;
  c.sr.psi = 0.0;  // no SR episodes: every simulated episode is PT's
  c.pt.threshold = 14;
  c.pt.exit_consecutive = 2;
  c.pt.max_sim_episodes = 6;
  c.sim_horizon = 12;
  Trainer t(c);
  std::vector<EpisodeRecord> rows;
  t.run([&](const EpisodeRecord& r) { rows.push_back(r); });
  ASSERT_GT(t.pt().entries(), 0) << "test setup: PT never triggered";
  bool armed = false;
  for (std::size_t i = 0; i + 1 < rows.size(); ++i) {
    const auto& r = rows[i];
    if (r.real && r.pt_mode == PtMode::armed) armed = true;
    if (r.real && r.pt_mode == PtMode::ve_training) {
      EXPECT_TRUE(armed);
      EXPECT_LT(r.avg40_real, c.pt.threshold);
      // From here: simulated episodes until the exit rule holds, then real.
      std::size_t j = i + 1;
      int streak = 0, spent = 0;
      while (j < rows.size() && !rows[j].real) {
        ++spent;
        streak = rows[j].reached_horizon ? streak + 1 : 0;
        const bool should_exit = streak >= c.pt.exit_consecutive || spent >= c.pt.max_sim_episodes;
        EXPECT_EQ(rows[j].pt_mode, should_exit ? PtMode::off : PtMode::ve_training) << "row " << j;
        ++j;
        if (should_exit) break;
      }
      EXPECT_GE(spent, 1);
      if (j < rows.size()) {
        EXPECT_TRUE(rows[j].real) << "back to the plant after the exit, row " << j;
      }
      armed = false;
      i = j - 1;
    }
  }
}

TEST(Trainer, SameSeedAndConfigGiveBitIdenticalRunFolders) {
  TrainConfig c = sim_heavy("imb");
  c.episodes = 15;
  c.record_wall_time = false;
  const auto base = std::filesystem::temp_directory_path() / "imb_train_det";
  std::filesystem::remove_all(base);
  RunOptions o;
  o.progress = false;
  o.out_dir = base / "a";
  run_training(c, o);
  o.out_dir = base / "b";
  run_training(c, o);
  auto slurp = [](const std::filesystem::path& p) {
    std::ifstream f(p, std::ios::binary);
    std::stringstream ss;
    ss << f.rdbuf();
    return ss.str();
  };
  for (const char* f : {"episodes.csv", "final.imb", "best.imb", "config.toml", "summary.json"}) {
    const std::string a = slurp(base / "a" / f), b = slurp(base / "b" / f);
    EXPECT_FALSE(a.empty()) << f;
    EXPECT_EQ(a, b) << f;
  }
  EXPECT_EQ(slurp(base / "a" / "episodes.csv").rfind(kEpisodesHeader, 0), 0u);
  // A different seed must change the run (the comparison above is not vacuous).
  c.seed = 6;
  o.out_dir = base / "c";
  run_training(c, o);
  EXPECT_NE(slurp(base / "a" / "episodes.csv"), slurp(base / "c" / "episodes.csv"));
  std::filesystem::remove_all(base);
}

double mean_length(const std::function<double(const imb::plant::CartPoleState&)>& policy) {
  std::mt19937_64 rng(1234);
  double total = 0;
  for (int e = 0; e < 10; ++e) {
    imb::plant::CartPole p;
    p.reset(rng);
    imb::plant::StepResult r{};
    do {
      r = p.step(policy(p.state()));
    } while (!r.terminated && !r.truncated);
    total += p.steps();
  }
  return total / 10.0;
}

// A property over seeds, not one trajectory: on every one of three seeds,
// the best actor of a 40-episode DDPG run (an actor that acted on the plant)
// lasts, noise-free, over 5x as long as a random policy. Measured margin:
// bench/results/training-smoke.md.
TEST(Trainer, ShortRunsClearlyBeatARandomPolicyOnEverySeed) {
#if IMBRT_SANITIZED
  GTEST_SKIP() << "3 x 40 training episodes take minutes under ASan; the Release suite runs this";
#endif
  std::mt19937_64 rng(99);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const double random = mean_length([&](const imb::plant::CartPoleState&) { return u(rng); });
  for (const int seed : {10, 30, 50}) {
    TrainConfig c;  // defaults, short
    c.variant = "ddpg";
    c.seed = seed;
    c.episodes = 40;
    Trainer t(c);
    t.run(nullptr);
    Mlp best = t.agent().actor();
    std::copy(t.best().actor.begin(), t.best().actor.end(), best.params());
    const ObsNormaliser& norm = t.normaliser();
    const double trained = mean_length([&](const imb::plant::CartPoleState& s) {
      const double p[4] = {s.x, s.x_dot, s.theta, s.theta_dot};
      float n[4], a = 0;
      for (int k = 0; k < 4; ++k) n[k] = (static_cast<float>(p[k]) - norm.offset[k]) * norm.scale[k];
      best.forward_one(n, &a);
      return static_cast<double>(a);
    });
    EXPECT_GT(trained, 5.0 * random) << "seed " << seed << ": random " << random << ", trained " << trained;
  }
}

}  // namespace

namespace {

// A gated run whose gate arms early and validates on short VE episodes.
TrainConfig small_gated_run(int episodes) {
  TrainConfig c = sim_heavy("ddpg-gated");
  c.episodes = episodes;
  c.gate.episodes = 2;
  c.gate.horizon = 60;
  c.gate.arm_score = 12;
  c.final_eval.episodes = 0;
  return c;
}

// The gate as documented: before it arms, the learner acts; once armed, the
// generation that acts on the plant changes only when a learner scored at
// least the deployed actor's VE score, or when a collapse restored the best.
TEST(Gate, OnlyValidatedLearnersReplaceTheDeployedActor) {
  Trainer t(small_gated_run(40));
  std::vector<EpisodeRecord> rows;
  t.run([&](const EpisodeRecord& r) { rows.push_back(r); });
  ASSERT_TRUE(t.gate_armed()) << "test setup: the gate never armed";
  int deploys = 0, refusals = 0;
  for (std::size_t i = 0; i + 1 < rows.size(); ++i) {
    const EpisodeRecord& r = rows[i];
    if (!std::isnan(r.gate_learner)) {
      EXPECT_EQ(r.deployed_learner, r.gate_learner >= r.gate_deployed) << "episode " << r.episode;
      (r.deployed_learner ? deploys : refusals) += 1;
    }
    const EpisodeRecord& next = rows[i + 1];
    if (r.deployed_generation > 0 && !r.deployed_learner && !r.restored_best) {
      EXPECT_EQ(next.deployed_generation, r.deployed_generation) << "episode " << next.episode;
    }
  }
  EXPECT_GT(deploys, 0);
  EXPECT_GT(refusals, 0) << "test setup: every learner passed, the gate was never tested";
}

// With reward shaping the gate compares shaped returns, not lengths: a real
// episode's score is below its length, and the VE scores (means of
// gate.episodes returns) are no longer multiples of 1 / gate.episodes.
// Without shaping both are the lengths, so the control run must show none.
TEST(Gate, ComparesTheShapedReturnWhenTheRewardIsShaped) {
  for (const double weight : {0.0, 1.0}) {
    TrainConfig c = small_gated_run(30);
    c.reward.theta_weight = weight;
    Trainer t(c);
    int fractional_ve_scores = 0, scored = 0;
    t.run([&](const EpisodeRecord& r) {
      if (!r.real) return;
      if (weight == 0) {
        EXPECT_EQ(r.score, r.steps) << "episode " << r.episode;
      } else {
        EXPECT_LT(r.score, r.steps) << "episode " << r.episode;
      }
      if (std::isnan(r.gate_learner)) return;
      ++scored;
      const double units = r.gate_learner * c.gate.episodes;
      fractional_ve_scores += units != std::round(units);
    });
    ASSERT_GT(scored, 0) << "test setup: the gate never validated a learner";
    EXPECT_EQ(fractional_ve_scores, weight == 0 ? 0 : scored);
  }
}

// best.imb is an actor that acted on the plant: its snapshot equals the
// actor of some real episode, never the learner after untested updates.
TEST(Gate, BestIsAnActorThatActedOnThePlant) {
  TrainConfig c = sim_heavy("ddpg");
  c.episodes = 12;
  c.final_eval.episodes = 0;
  Trainer t(c);
  std::vector<std::vector<float>> acted;
  std::vector<float> before(t.agent().actor().params(), t.agent().actor().params() + t.agent().actor().param_count());
  t.run([&](const EpisodeRecord& r) {
    if (r.real) acted.push_back(before);
    before.assign(t.agent().actor().params(), t.agent().actor().params() + t.agent().actor().param_count());
  });
  EXPECT_NE(std::find(acted.begin(), acted.end(), t.best().actor), acted.end());
  EXPECT_NE(t.best().actor, before) << "test setup: the last update left the actor where the best was";
}

}  // namespace

namespace {

// The keys reach the run: TD3's twin critics in the agent, and the
// per-real-step budget's update count (budget.updates_per_real_step x real
// steps, no floor, none after a simulated episode) for plain DDPG.
TEST(Trainer, Td3AndThePerRealStepBudgetWorkOnPlainDdpg) {
  TrainConfig c = small_test_run("ddpg", 3, 6);
  c.min_updates_per_episode = 0;
  EXPECT_FALSE(Trainer(ResolvedConfig(c)).agent().params().twin_critics);
  c.td3.enabled = VariantSwitch::on;
  c.budget.per_real_step = VariantSwitch::on;
  c.budget.updates_per_real_step = 0.5;
  Trainer t{ResolvedConfig(c)};
  EXPECT_TRUE(t.agent().params().twin_critics);
  EXPECT_EQ(t.agent().params().policy_delay, c.td3.policy_delay);
  std::int64_t expected = 0;
  std::int64_t seen_real = 0;
  t.run([&](const EpisodeRecord&) {
    const std::int64_t steps = t.real_steps() - seen_real;
    seen_real = t.real_steps();
    if (t.real_steps() >= c.learning_starts) expected += std::lround(0.5 * static_cast<double>(steps));
  });
  EXPECT_GT(t.updates(), 0);
  EXPECT_EQ(t.updates(), expected);
}

// budget.hold_lr_fraction: the learning rates drop while the plant holds
// plant.max_steps for budget.hold_episodes real episodes in a row, and come back after a failure.
TEST(Trainer, LearningRateDropsOnlyWhileThePlantHolds) {
  TrainConfig c = small_test_run("ddpg", 4, 40);
  c.plant.max_steps = 20;  // short enough that held and failed episodes both occur
  c.budget.hold_episodes = 2;
  c.budget.hold_lr_fraction = 0.25;
  Trainer t{ResolvedConfig(c)};
  int streak = 0, holding_episodes = 0, dropped_back = 0;
  bool was_holding = false;
  t.run([&](const EpisodeRecord& r) {
    if (!r.real) return;
    streak = r.steps >= c.plant.max_steps ? streak + 1 : 0;
    const bool holding = streak >= c.budget.hold_episodes;
    EXPECT_EQ(t.holding(), holding) << "real episode " << r.real_index;
    EXPECT_EQ(t.agent().lr_scale(), holding ? 0.25f : 1.0f) << "real episode " << r.real_index;
    holding_episodes += holding;
    dropped_back += was_holding && !holding;
    was_holding = holding;
  });
  EXPECT_GT(holding_episodes, 0);
  EXPECT_GT(dropped_back, 0);
}

}  // namespace
