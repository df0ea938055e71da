#pragma once
// Discrete-time LQR for the cart-pole linearised at the upright equilibrium.
// The linear model is the Jacobian of the plant's own Euler step (central
// differences on the double-precision dynamics), so the gains fit exactly the
// discretisation the controller runs on. Gains are in ACTION units:
// a = -K s, clamped to [-1, 1]; force = force_mag * a.
#include <array>
#include <stdexcept>

#include "core/nn/eigen.hpp"  // first: Eigen's core is read there
#include <Eigen/Dense>
#include "sim/cartpole.hpp"

namespace imb::plant {

struct LqrWeights {
  // State cost diag(x, x_dot, theta, theta_dot) and action cost r.
  std::array<double, 4> q{1.0, 1.0, 10.0, 1.0};
  double r = 1.0;
  int max_iterations = 100000;
  double tolerance = 1e-11;  // max |P_{k+1} - P_k| to stop the Riccati iteration
};

struct LinearModel {
  Eigen::Matrix4d a;  // s' = A s + B u (u = action, not force)
  Eigen::Vector4d b;
};

inline Eigen::Vector4d to_vector(const CartPoleState& s) {
  const std::array<double, 4> a = as_array(s);
  return {a[0], a[1], a[2], a[3]};
}

inline CartPoleState to_state(const Eigen::Vector4d& v) { return {v[0], v[1], v[2], v[3]}; }

inline LinearModel linearise_upright(const CartPoleParams& p) {
  constexpr double h = 1e-6;
  LinearModel m;
  for (int j = 0; j < 4; ++j) {
    Eigen::Vector4d d = Eigen::Vector4d::Zero();
    d[j] = h;
    const Eigen::Vector4d plus = to_vector(cartpole_dynamics(p, to_state(d), 0.0));
    const Eigen::Vector4d minus = to_vector(cartpole_dynamics(p, to_state(-d), 0.0));
    m.a.col(j) = (plus - minus) / (2 * h);
  }
  const Eigen::Vector4d up = to_vector(cartpole_dynamics(p, {}, p.force_mag * h));
  const Eigen::Vector4d down = to_vector(cartpole_dynamics(p, {}, -p.force_mag * h));
  m.b = (up - down) / (2 * h);
  return m;
}

// Iterates the discrete Riccati equation to its fixed point and returns K
// (1 x 4) with u = -K s. Throws if it does not converge.
inline std::array<double, 4> lqr_gains(const CartPoleParams& p, const LqrWeights& w = {}) {
  const LinearModel m = linearise_upright(p);
  Eigen::Matrix4d q = Eigen::Vector4d(w.q[0], w.q[1], w.q[2], w.q[3]).asDiagonal();
  Eigen::Matrix4d pm = q;
  Eigen::RowVector4d k = Eigen::RowVector4d::Zero();
  for (int it = 0; it < w.max_iterations; ++it) {
    const double s = w.r + m.b.dot(pm * m.b);
    k = (m.b.transpose() * pm * m.a) / s;
    const Eigen::Matrix4d next = q + m.a.transpose() * pm * (m.a - m.b * k);
    const double change = (next - pm).cwiseAbs().maxCoeff();
    pm = 0.5 * (next + next.transpose());  // keep P symmetric against round-off
    if (change < w.tolerance * (1.0 + pm.cwiseAbs().maxCoeff())) {
      return {k[0], k[1], k[2], k[3]};
    }
  }
  throw std::runtime_error("lqr_gains: Riccati iteration did not converge");
}

// Whether u = -K s makes the linearised upright plant stable: every
// eigenvalue of A - B K inside the unit circle. (Q = 0 "converges" to K = 0,
// which does not.)
inline bool lqr_stabilises(const CartPoleParams& p, const std::array<double, 4>& k) {
  const LinearModel m = linearise_upright(p);
  const Eigen::RowVector4d kr(k[0], k[1], k[2], k[3]);
  const Eigen::Matrix4d closed = m.a - m.b * kr;
  const Eigen::EigenSolver<Eigen::Matrix4d> eig(closed, /*computeEigenvectors=*/false);
  if (eig.info() != Eigen::Success) return false;
  return eig.eigenvalues().cwiseAbs().maxCoeff() < 1.0;
}

// a = -K s, clamped to the actuator range.
inline double lqr_action(const std::array<double, 4>& k, const CartPoleState& s) {
  return clamp_action(-(k[0] * s.x + k[1] * s.x_dot + k[2] * s.theta + k[3] * s.theta_dot));
}

}  // namespace imb::plant
