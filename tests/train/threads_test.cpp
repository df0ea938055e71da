// Training on several threads gives the bits of one thread (docs/trainer.md,
// "Threads"): the networks' passes in parts, a DDPG update on a pool, and
// whole run folders of `imb train` with run.threads = 1 and 2.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "tests/train/train_test_util.hpp"
#include "tools/train/ddpg.hpp"
#include "tools/train/mlp.hpp"
#include "tools/train/run_folder_format.hpp"
#include "tools/train/train_run.hpp"
#include "tools/train/worker_pool.hpp"
#include "tests/support/test_files.hpp"

namespace {

using namespace imb::train;
namespace fs = std::filesystem;

Matrix random_matrix(int rows, int cols, std::mt19937_64& rng) {
  std::normal_distribution<float> n(0.0f, 1.0f);
  Matrix m(rows, cols);
  for (int j = 0; j < cols; ++j)
    for (int i = 0; i < rows; ++i) m(i, j) = n(rng);
  return m;
}

bool same_bits(const Matrix& a, const Matrix& b) {
  return a.rows() == b.rows() && a.cols() == b.cols() &&
         std::memcmp(a.data(), b.data(), sizeof(float) * static_cast<std::size_t>(a.size())) == 0;
}

bool same_bits(const float* a, const float* b, std::size_t n) { return std::memcmp(a, b, sizeof(float) * n) == 0; }

TEST(WorkerPool, EveryPartRunsOnceAndSharesCoverTheRange) {
  WorkerPool pool(3);
  std::vector<int> hits(3, 0);
  for (int round = 0; round < 1000; ++round) pool.run([&](int part) { ++hits[static_cast<std::size_t>(part)]; });
  EXPECT_EQ(hits, std::vector<int>({1000, 1000, 1000}));
  for (long n : {0L, 31L, 64L, 100L, 256L, 1000L}) {
    long next = 0;
    for (int p = 0; p < 3; ++p) {
      const Range r = share_of(n, 3, p, 16, 32);
      if (r.size() == 0) continue;
      EXPECT_EQ(r.begin, next);
      EXPECT_EQ(r.begin % 16, 0);
      next = r.end;
    }
    EXPECT_EQ(next, n);
  }
}

TEST(WorkerPool, AnExceptionInAWorkerReachesTheCaller) {
  WorkerPool pool(2);
  EXPECT_THROW(pool.run([](int part) {
    if (part == 1) throw std::runtime_error("part 1");
  }),
               std::runtime_error);
  int ran = 0;
  pool.run([&](int part) { ran += part == 0 ? 1 : 0; });  // still usable
  EXPECT_EQ(ran, 1);
}

// forward / backward / parameter gradients in parts == the one-thread passes, bit for bit.
void expect_parts_match_serial(const std::vector<LayerSpec>& shape, int batch, int parts) {
  std::mt19937_64 rng(7);
  Mlp serial(shape);
  serial.init(rng, 0.3f);
  Mlp split(serial);
  const Matrix x = random_matrix(serial.in_dim(), batch, rng);
  Matrix d_serial = random_matrix(serial.out_dim(), batch, rng);
  Matrix d_split = d_serial;

  const Matrix out = serial.forward(x);
  serial.zero_grads();
  const Matrix d_in = serial.backward(d_serial, true, true);

  WorkerPool pool(parts);
  split.begin_forward(x);
  pool.run([&](int p) {
    const Range c = share_of(batch, parts, p, Mlp::kColumnGrain, Mlp::kMinColumnShare);
    if (c.size() > 0) split.forward_cols(c.begin, c.size());
  });
  split.begin_backward(d_split, true);
  pool.run([&](int p) {
    const Range c = share_of(batch, parts, p, Mlp::kColumnGrain, Mlp::kMinColumnShare);
    if (c.size() > 0) split.backward_cols(c.begin, c.size());
  });
  const auto& plan = split.grad_plan(parts);
  pool.run([&](int p) { split.param_grads(plan[static_cast<std::size_t>(p)]); });

  EXPECT_TRUE(same_bits(out, split.output())) << "forward, batch " << batch;
  EXPECT_TRUE(same_bits(d_in, split.input_grad())) << "input gradient, batch " << batch;
  EXPECT_TRUE(same_bits(serial.grads(), split.grads(), serial.param_count())) << "weight gradients, batch " << batch;
  // Every part got work, and the parts tile the parameters.
  std::size_t next = 0;
  for (const auto& part : plan) {
    EXPECT_EQ(part.begin, next);
    EXPECT_EQ(part.begin % 16, 0u);
    EXPECT_FALSE(part.pieces.empty());
    next = part.end;
  }
  EXPECT_EQ(next, serial.param_count());
}

TEST(MlpInParts, ActorCriticAndVeShapesGiveTheOneThreadBits) {
  for (int batch : {256, 100, 64, 48, 300}) {
    expect_parts_match_serial(mlp_shape(4, {64, 64}, 1, Activation::tanh), batch, 2);
    expect_parts_match_serial(mlp_shape(5, {64, 64}, 1, Activation::identity), batch, 2);
    expect_parts_match_serial(mlp_shape(5, {64, 64}, 4, Activation::identity), batch, 2);
  }
  // Widths that are no multiple of a SIMD packet, and three parts.
  expect_parts_match_serial(mlp_shape(5, {24, 40}, 3, Activation::tanh), 256, 3);
  expect_parts_match_serial(mlp_shape(5, {128, 96}, 1, Activation::tanh), 512, 2);
}

Batch random_batch(int n, std::mt19937_64& rng) {
  Batch b;
  constexpr int kDim = 4;  // the cart-pole's channels, as the DDPG under test
  b.resize(n, kDim);
  b.obs = random_matrix(kDim, n, rng);
  b.next_obs = random_matrix(kDim, n, rng);
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  for (int i = 0; i < n; ++i) {
    b.action(0, i) = u(rng);
    b.reward(0, i) = 1.0f;
    b.not_done(0, i) = i % 17 == 0 ? 0.0f : 1.0f;
  }
  return b;
}

void expect_ddpg_pool_matches_serial(const DdpgParams& p) {
  std::mt19937_64 init_a(5), init_b(5), data(6);
  Ddpg serial(p, 4, init_a), threaded(p, 4, init_b);
  WorkerPool pool(2);
  threaded.set_pool(&pool);
  for (int u = 0; u < 12; ++u) {
    const Batch b = random_batch(256, data);
    const UpdateStats a = serial.update(b);
    const UpdateStats c = threaded.update(b);
    EXPECT_EQ(std::memcmp(&a.critic_loss, &c.critic_loss, sizeof(float)), 0);
    EXPECT_EQ(std::memcmp(&a.mean_q, &c.mean_q, sizeof(float)), 0);
  }
  const Ddpg::Weights ws = serial.weights(), wt = threaded.weights();
  EXPECT_EQ(ws.actor, wt.actor);
  EXPECT_EQ(ws.critic, wt.critic);
  EXPECT_EQ(ws.critic2, wt.critic2);
  EXPECT_EQ(ws.actor_t, wt.actor_t);
  EXPECT_EQ(ws.critic_t, wt.critic_t);
  EXPECT_EQ(ws.critic2_t, wt.critic2_t);
}

TEST(DdpgOnAPool, PlainDdpgAndTd3GiveTheOneThreadBits) {
  expect_ddpg_pool_matches_serial(DdpgParams{});
  DdpgParams td3;
  td3.twin_critics = true;
  td3.target_noise = 0.2f;
  td3.policy_delay = 2;
  expect_ddpg_pool_matches_serial(td3);
}

using imb_test::slurp;

fs::path run_with_threads(TrainConfig c, int threads) {
  c.threads = threads;
  const fs::path dir =
      fs::temp_directory_path() / ("imb_threads_" + c.variant + "_" + std::to_string(threads) + "_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  RunOptions o;
  o.progress = false;
  o.out_dir = dir;
  run_training(c, o);
  return dir;
}

// A short run of each variant (batch 128: two column shares of 64), every file of the folder.
class RunFolderThreads : public ::testing::TestWithParam<std::string> {};

TEST_P(RunFolderThreads, OneAndTwoThreadsWriteTheSameFolder) {
  TrainConfig c = small_test_run(GetParam(), 10, 12);
  c.record_wall_time = false;
  c.batch = 128;
  c.ve_batch = 128;
  c.learning_starts = 128;
  c.ve_min_transitions = 128;
  c.ve_train_steps = 20;
  c.max_updates_per_episode = 40;
  c.min_updates_per_episode = 10;
  c.budget.updates_per_real_step = 0.5;
  c.sr.ep_min = -100;
  c.sr.ep_max = 100;
  c.sim_horizon = 30;
  c.gate.episodes = 2;
  c.gate.horizon = 100;
  c.gate.arm_score = 15;
  c.rollout.per_real_step = 0.2;
  c.rollout.error_bad = 10.0;
  c.final_eval.episodes = 3;
  const fs::path one = run_with_threads(c, 1), two = run_with_threads(c, 2);
  for (const char* f : kFinishedRunFiles) {
    ASSERT_TRUE(fs::exists(one / f)) << f;
    EXPECT_TRUE(slurp(one / f) == slurp(two / f)) << f << " differs between --threads 1 and --threads 2";
  }
  ASSERT_EQ(fs::exists(one / kDeployedBlob), fs::exists(two / kDeployedBlob));
  if (fs::exists(one / kDeployedBlob)) {
    EXPECT_TRUE(slurp(one / kDeployedBlob) == slurp(two / kDeployedBlob)) << kDeployedBlob;
  }
  EXPECT_EQ(slurp(one / kConfigToml).find("threads"), std::string::npos) << "config.toml records no thread count";
  fs::remove_all(one);
  fs::remove_all(two);
}

INSTANTIATE_TEST_SUITE_P(Variants, RunFolderThreads, ::testing::Values("imb-gated-early", "gated-mbpo", "imb-ens"),
                         [](const auto& info) {
                           std::string n = info.param;
                           for (char& ch : n)
                             if (ch == '-') ch = '_';
                           return n;
                         });

}  // namespace
