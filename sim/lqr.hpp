#pragma once
// Discrete-time LQR of a plant's linearisation at its operating point,
// generic over the dimension: the linear model is the Jacobian of the plant's
// own step (central differences on the double-precision dynamics, in
// deviation coordinates: the operating point is 0), so the gains fit exactly
// the discretisation the controller runs on. Gains are in ACTION units:
// a = -K x, clamped to [-1, 1]. A plant's task (sim/plant_sim.hpp) gives its
// step in these coordinates (lqr_step); the cart-pole's wrappers follow.
#include <array>
#include <stdexcept>

#include "core/nn/eigen.hpp"  // first: Eigen's core is read there
#include <Eigen/Dense>
#include "sim/cartpole.hpp"

namespace imb::plant {

template <int N>
struct LinearModelN {
  Eigen::Matrix<double, N, N> a;  // x' = A x + B u (u = action)
  Eigen::Matrix<double, N, 1> b;
};

template <int N>
Eigen::Matrix<double, N, 1> to_eigen(const std::array<double, N>& x) {
  Eigen::Matrix<double, N, 1> v;
  for (int i = 0; i < N; ++i) v[i] = x[static_cast<std::size_t>(i)];
  return v;
}

// step(x, action) -> x' at x = 0, action = 0, by central differences.
template <int N, class Step>
LinearModelN<N> linearise(Step&& step) {
  constexpr double h = 1e-6;
  LinearModelN<N> m;
  for (int j = 0; j < N; ++j) {
    std::array<double, N> d{};
    d[static_cast<std::size_t>(j)] = h;
    std::array<double, N> md;
    md.fill(-0.0);  // -d, as a negated vector: the other entries are -0
    md[static_cast<std::size_t>(j)] = -h;
    const Eigen::Matrix<double, N, 1> plus = to_eigen<N>(step(d, 0.0));
    const Eigen::Matrix<double, N, 1> minus = to_eigen<N>(step(md, 0.0));
    m.a.col(j) = (plus - minus) / (2 * h);
  }
  const Eigen::Matrix<double, N, 1> up = to_eigen<N>(step(std::array<double, N>{}, h));
  const Eigen::Matrix<double, N, 1> down = to_eigen<N>(step(std::array<double, N>{}, -h));
  m.b = (up - down) / (2 * h);
  return m;
}

// Iterates the discrete Riccati equation to its fixed point and returns K
// (1 x N) with u = -K x. Throws if it does not converge.
template <int N>
std::array<double, N> lqr_gains(const LinearModelN<N>& m, const std::array<double, N>& q_diag, double r,
                                int max_iterations = 100000, double tolerance = 1e-11) {
  using Mat = Eigen::Matrix<double, N, N>;
  const Mat q = to_eigen<N>(q_diag).asDiagonal();
  Mat pm = q;
  Eigen::Matrix<double, 1, N> k = Eigen::Matrix<double, 1, N>::Zero();
  for (int it = 0; it < max_iterations; ++it) {
    const double s = r + m.b.dot(pm * m.b);
    k = (m.b.transpose() * pm * m.a) / s;
    const Mat next = q + m.a.transpose() * pm * (m.a - m.b * k);
    const double change = (next - pm).cwiseAbs().maxCoeff();
    pm = 0.5 * (next + next.transpose());  // keep P symmetric against round-off
    if (change < tolerance * (1.0 + pm.cwiseAbs().maxCoeff())) {
      std::array<double, N> out{};
      for (int i = 0; i < N; ++i) out[static_cast<std::size_t>(i)] = k[i];
      return out;
    }
  }
  throw std::runtime_error("lqr_gains: Riccati iteration did not converge");
}

// Whether u = -K x makes the linear model stable: every eigenvalue of
// A - B K inside the unit circle. (Q = 0 "converges" to K = 0, which does not.)
template <int N>
bool lqr_stabilises(const LinearModelN<N>& m, const std::array<double, N>& k) {
  Eigen::Matrix<double, 1, N> kr;
  for (int i = 0; i < N; ++i) kr[i] = k[static_cast<std::size_t>(i)];
  const Eigen::Matrix<double, N, N> closed = m.a - m.b * kr;
  const Eigen::EigenSolver<Eigen::Matrix<double, N, N>> eig(closed, /*computeEigenvectors=*/false);
  if (eig.info() != Eigen::Success) return false;
  return eig.eigenvalues().cwiseAbs().maxCoeff() < 1.0;
}

// ---- the cart-pole's (its state is the LQR's coordinates) -------------------

struct LqrWeights {
  // State cost diag(x, x_dot, theta, theta_dot) and action cost r.
  std::array<double, 4> q{1.0, 1.0, 10.0, 1.0};
  double r = 1.0;
  int max_iterations = 100000;
  double tolerance = 1e-11;  // max |P_{k+1} - P_k| to stop the Riccati iteration
};

using LinearModel = LinearModelN<4>;

inline LinearModel linearise_upright(const CartPoleParams& p) {
  return linearise<4>([&](const std::array<double, 4>& x, double a) { return CartPoleTask::lqr_step(p, x, a); });
}

inline std::array<double, 4> lqr_gains(const CartPoleParams& p, const LqrWeights& w = {}) {
  return lqr_gains<4>(linearise_upright(p), w.q, w.r, w.max_iterations, w.tolerance);
}

inline bool lqr_stabilises(const CartPoleParams& p, const std::array<double, 4>& k) {
  return lqr_stabilises<4>(linearise_upright(p), k);
}

// a = -K s, clamped to the actuator range.
inline double lqr_action(const std::array<double, 4>& k, const CartPoleState& s) {
  return clamp_action(-(k[0] * s.x + k[1] * s.x_dot + k[2] * s.theta + k[3] * s.theta_dot));
}

}  // namespace imb::plant
