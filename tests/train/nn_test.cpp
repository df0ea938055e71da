// Networks and optimiser: backpropagation against finite differences, one
// Adam step against a hand computation, the soft update.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "tools/train/adam.hpp"
#include "tools/train/ddpg.hpp"
#include "tools/train/mlp.hpp"

namespace {

using namespace imb::train;

// loss = sum(R .* f(X)) for a fixed random R: d loss / d out = R.
double loss_of(Mlp& net, const Matrix& x, const Matrix& r) {
  return static_cast<double>(net.forward(x).cwiseProduct(r).sum());
}

TEST(Mlp, BackpropMatchesFiniteDifferences) {
  std::mt19937_64 rng(3);
  Mlp net({{3, 6, Activation::tanh}, {6, 5, Activation::relu}, {5, 2, Activation::tanh}});
  net.init(rng, 0.5f);
  std::normal_distribution<float> n(0.0f, 1.0f);
  Matrix x(3, 7), r(2, 7);
  for (int j = 0; j < 7; ++j) {
    for (int i = 0; i < 3; ++i) x(i, j) = n(rng);
    for (int i = 0; i < 2; ++i) r(i, j) = n(rng);
  }
  net.forward(x);
  Matrix d = r;
  net.zero_grads();
  const Matrix d_in = net.backward(d, true, true);
  const std::vector<float> g(net.grads(), net.grads() + net.param_count());

  const float eps = 1e-3f;
  int checked = 0;
  for (std::size_t p = 0; p < net.param_count(); ++p) {
    const float keep = net.params()[p];
    net.params()[p] = keep + eps;
    const double up = loss_of(net, x, r);
    net.params()[p] = keep - eps;
    const double down = loss_of(net, x, r);
    net.params()[p] = keep;
    const double fd = (up - down) / (2.0 * eps);
    EXPECT_NEAR(g[p], fd, 2e-3 + 2e-2 * std::abs(fd)) << "parameter " << p;
    ++checked;
  }
  EXPECT_GT(checked, 60);
  for (int j = 0; j < 7; ++j)
    for (int i = 0; i < 3; ++i) {
      Matrix xp = x, xm = x;
      xp(i, j) += eps;
      xm(i, j) -= eps;
      const double fd = (loss_of(net, xp, r) - loss_of(net, xm, r)) / (2.0 * eps);
      EXPECT_NEAR(d_in(i, j), fd, 2e-3 + 2e-2 * std::abs(fd));
    }
}

TEST(Mlp, ForwardOneEqualsBatchedForward) {
  std::mt19937_64 rng(4);
  Mlp net(mlp_shape(4, {64, 64}, 1, Activation::tanh));
  net.init(rng, 0.3f);
  Matrix x = Matrix::Random(4, 5);
  const Matrix y = net.forward(x);
  for (int j = 0; j < 5; ++j) {
    float out = 0;
    net.forward_one(x.col(j).data(), &out);
    EXPECT_NEAR(out, y(0, j), 1e-6f);
  }
}

TEST(Adam, TwoStepsMatchHandComputation) {
  AdamParams ap;
  ap.lr = 0.1f;
  Adam opt(2, ap);
  float p[2] = {1.0f, -2.0f};
  const float g1[2] = {0.5f, -4.0f};
  const float g2[2] = {-1.0f, 2.0f};
  opt.step(p, g1);
  // Step 1: m_hat = g, v_hat = g^2 -> p -= lr * g / (|g| + eps).
  EXPECT_NEAR(p[0], 1.0f - 0.1f * 0.5f / (0.5f + 1e-8f), 1e-6f);
  EXPECT_NEAR(p[1], -2.0f + 0.1f, 1e-6f);
  opt.step(p, g2);
  for (int i = 0; i < 2; ++i) {
    const double b1 = 0.9, b2 = 0.999;
    const double g1d = g1[i], g2d = g2[i];
    const double m = (1 - b1) * (b1 * g1d) + (1 - b1) * g2d;  // b1 * m1 + (1 - b1) g2
    const double v = b2 * ((1 - b2) * g1d * g1d) + (1 - b2) * g2d * g2d;
    const double mh = m / (1 - b1 * b1), vh = v / (1 - b2 * b2);
    const double p1 = i == 0 ? 1.0 - 0.1 * 0.5 / 0.5 : -2.0 + 0.1;
    EXPECT_NEAR(p[i], p1 - 0.1 * mh / (std::sqrt(vh) + 1e-8), 1e-5) << i;
  }
  EXPECT_EQ(opt.steps(), 2);
}

// The packed (SIMD) update must give the scalar loop's bits: a 37-parameter
// Adam (packed body + scalar tail) against 37 one-parameter Adams (tail only).
TEST(Adam, PackedStepIsTheScalarStepBitForBit) {
  constexpr int kN = 37;
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<float> u(-3.0f, 3.0f);
  float packed[kN], scalar[kN];
  for (int i = 0; i < kN; ++i) packed[i] = scalar[i] = u(rng);
  Adam whole(kN, AdamParams{});
  std::vector<Adam> single(kN, Adam(1, AdamParams{}));
  for (int step = 0; step < 5; ++step) {
    float g[kN];
    for (float& gi : g) gi = u(rng) * (step == 2 ? 1e-6f : 1.0f);
    whole.step(packed, g);
    for (int i = 0; i < kN; ++i) single[i].step(&scalar[i], &g[i]);
    for (int i = 0; i < kN; ++i) ASSERT_EQ(packed[i], scalar[i]) << "step " << step << " element " << i;
  }
}

TEST(SoftUpdate, IsPolyakAveraging) {
  std::mt19937_64 rng(5);
  Mlp a(mlp_shape(3, {4}, 1, Activation::identity)), b(a.layers());
  a.init(rng, 0.1f);
  b.init(rng, 0.1f);
  const std::vector<float> before(a.params(), a.params() + a.param_count());
  soft_update(a, b, 0.25f);
  for (std::size_t i = 0; i < a.param_count(); ++i)
    EXPECT_FLOAT_EQ(a.params()[i], 0.75f * before[i] + 0.25f * b.params()[i]);
  soft_update(a, b, 1.0f);
  for (std::size_t i = 0; i < a.param_count(); ++i) EXPECT_EQ(a.params()[i], b.params()[i]);
}

TEST(Ddpg, CriticLearnsTerminalAndBootstrappedTargets) {
  // Two transitions: terminal (target = r = 1) and a self-loop with
  // bootstrap (target -> 1 / (1 - gamma)). The critic must fit both.
  std::mt19937_64 rng(6);
  DdpgParams p;
  p.gamma = 0.5f;
  p.tau = 0.05f;
  Ddpg agent(p, 4, rng);
  Batch b;
  b.resize(2, 4);
  b.obs.setZero();
  b.next_obs.setZero();
  b.obs(0, 0) = 1.0f;
  b.next_obs(0, 0) = 1.0f;
  b.action.setZero();
  b.reward.setOnes();
  b.not_done << 0.0f, 1.0f;
  for (int i = 0; i < 3000; ++i) agent.update(b);
  Matrix in(5, 2);
  in.setZero();
  in(0, 0) = 1.0f;
  Matrix q = agent.critic().forward(in);  // at the stored action a = 0
  EXPECT_NEAR(q(0, 0), 1.0f, 0.15f);        // terminal: no bootstrap
  EXPECT_GT(q(0, 1), 1.5f);                 // 1 + gamma * Q(s', mu'(s')) ~ 2
}

TEST(Ddpg, LearningRateScaleZeroFreezesActorAndCritics) {
  std::mt19937_64 rng(7);
  DdpgParams p;
  p.twin_critics = true;
  Ddpg agent(p, 4, rng);
  Batch b;
  b.resize(4, 4);
  b.obs.setConstant(0.3f);
  b.next_obs.setConstant(-0.2f);
  b.action.setConstant(0.5f);
  b.reward.setOnes();
  b.not_done.setOnes();
  const auto learned = [&] {
    const Ddpg::Weights w = agent.weights();
    std::vector<float> all = w.actor;
    all.insert(all.end(), w.critic.begin(), w.critic.end());
    all.insert(all.end(), w.critic2.begin(), w.critic2.end());
    return all;
  };
  agent.set_lr_scale(0.0f);
  const std::vector<float> before = learned();
  for (int i = 0; i < 4; ++i) agent.update(b);
  EXPECT_EQ(learned(), before);
  agent.set_lr_scale(1.0f);
  for (int i = 0; i < 4; ++i) agent.update(b);
  EXPECT_NE(learned(), before);
}

}  // namespace
