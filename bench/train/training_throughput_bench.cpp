// Training throughput of the DDPG core on one thread.
//   BM_TrainStep: one real environment step (actor action + noise + plant +
//     buffer insert) followed by one DDPG update (critic + actor + soft
//     updates) on a batch sampled from the buffer -- the unit the paper's
//     "one update per step" DDPG costs.
//   BM_DdpgUpdate: the update alone, on a fixed pre-sampled batch.
//   BM_TrainStepThreads/B/H/T: BM_TrainStep on a WorkerPool of T threads (the
//     same bits for every T), timed in wall seconds: its rate is per wall second.
// Effective FLOP/s counts 2 FLOPs per multiply-accumulate of every matmul
// of forward and backward passes (Ddpg::update_macs_per_sample() x batch);
// bias, activation, Adam and sampling work are not counted.
#include <benchmark/benchmark.h>

#include <random>

#include "sim/cartpole.hpp"
#include "tools/train/ddpg.hpp"
#include "tools/train/noise.hpp"
#include "tools/train/replay_buffer.hpp"

namespace {

using namespace imb::train;

constexpr int kDim = 4;  // the cart-pole's observation

ObsNormaliser normaliser() {
  ObsNormaliser n(kDim);
  const float s[4] = {2.4f, 3.0f, 0.2095f, 3.5f};
  for (int k = 0; k < 4; ++k) n.scale[k] = 1.0f / s[k];
  return n;
}

// Steps the plant with action a, stores the transition, resets after an episode end.
void step_and_store(imb::plant::CartPole& plant, ReplayBuffer& buf, std::mt19937_64& rng, double a) {
  const auto s = plant.state();
  const auto r = plant.step(a);
  const auto s2 = plant.state();
  const double p[4] = {s.x, s.x_dot, s.theta, s.theta_dot};
  const double q[4] = {s2.x, s2.x_dot, s2.theta, s2.theta_dot};
  Transition t{};
  for (int k = 0; k < 4; ++k) {
    t.obs[k] = static_cast<float>(p[k]);
    t.next_obs[k] = static_cast<float>(q[k]);
  }
  t.action = static_cast<float>(a);
  t.reward = 1.0f;
  t.terminal = r.terminated;
  buf.add(t);
  if (r.terminated || r.truncated) plant.reset(rng);
}

void fill_buffer(ReplayBuffer& buf, std::mt19937_64& rng, int n) {
  imb::plant::CartPole plant;
  std::uniform_real_distribution<double> u(-1, 1);
  plant.reset(rng);
  for (int i = 0; i < n; ++i) {
    step_and_store(plant, buf, rng, u(rng));
  }
}

void set_counters(benchmark::State& state, const Ddpg& agent, int batch) {
  const double flops = 2.0 * static_cast<double>(agent.update_macs_per_sample()) * batch;
  state.counters["steps_per_s"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
  state.counters["GFLOP_per_s"] = benchmark::Counter(
      flops * static_cast<double>(state.iterations()) * 1e-9, benchmark::Counter::kIsRate);
  state.counters["MFLOP_per_update"] = flops * 1e-6;
}

void train_step_loop(benchmark::State& state, WorkerPool* pool) {
  const int batch = static_cast<int>(state.range(0));
  const int hidden = static_cast<int>(state.range(1));
  std::mt19937_64 rng(1);
  DdpgParams p;
  p.actor_hidden = {hidden, hidden};
  p.critic_hidden = {hidden, hidden};
  Ddpg agent(p, kDim, rng);
  agent.set_pool(pool);
  ReplayBuffer buf(200000, kDim);
  fill_buffer(buf, rng, 10000);
  const ObsNormaliser norm = normaliser();
  ExplorationNoise noise({});
  imb::plant::CartPole plant;
  plant.reset(rng);
  Batch b;
  b.resize(batch, kDim);
  for (auto _ : state) {
    const auto s = plant.state();
    float n[4];
    const double ph[4] = {s.x, s.x_dot, s.theta, s.theta_dot};
    for (int k = 0; k < 4; ++k) n[k] = static_cast<float>(ph[k]) * norm.scale[k];
    step_and_store(plant, buf, rng, imb::plant::clamp_action(agent.act(n) + noise.sample(rng)));
    b.simulated = 0;
    sample_into(buf, norm, rng, 0, batch, b, pool);
    benchmark::DoNotOptimize(agent.update(b));
  }
  set_counters(state, agent, batch);
}

void BM_TrainStep(benchmark::State& state) { train_step_loop(state, nullptr); }
BENCHMARK(BM_TrainStep)->Args({256, 64})->Args({128, 64})->Unit(benchmark::kMicrosecond);

void BM_TrainStepThreads(benchmark::State& state) {
  WorkerPool pool(static_cast<int>(state.range(2)));
  train_step_loop(state, &pool);
}
BENCHMARK(BM_TrainStepThreads)->Args({256, 64, 1})->Args({256, 64, 2})->UseRealTime()->Unit(benchmark::kMicrosecond);

void BM_DdpgUpdate(benchmark::State& state) {
  const int batch = static_cast<int>(state.range(0));
  std::mt19937_64 rng(2);
  Ddpg agent(DdpgParams{}, kDim, rng);
  ReplayBuffer buf(20000, kDim);
  fill_buffer(buf, rng, 10000);
  Batch b;
  b.resize(batch, kDim);
  sample_into(buf, normaliser(), rng, 0, batch, b);
  for (auto _ : state) benchmark::DoNotOptimize(agent.update(b));
  set_counters(state, agent, batch);
}
BENCHMARK(BM_DdpgUpdate)->Arg(256)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
