#pragma once
// Adam (Kingma & Ba 2015) over a flat parameter buffer, with bias correction:
//   m <- b1 m + (1-b1) g;  v <- b2 v + (1-b2) g^2
//   p <- p - lr * (m / (1-b1^t)) / (sqrt(v / (1-b2^t)) + eps)
#include "core/nn/eigen.hpp"
#include <cmath>
#include <cstddef>
#include <vector>

namespace imb::train {

struct AdamParams {
  float lr = 1e-3f;
  float beta1 = 0.9f;
  float beta2 = 0.999f;
  float eps = 1e-8f;
};

class Adam {
 public:
  Adam(std::size_t n, AdamParams p) : p_(p), m_(n, 0.0f), v_(n, 0.0f) {}

  void step(float* params, const float* grads) {
    ++t_;
    beta1_t_ *= p_.beta1;  // running beta^t: libm's pow differs between CPUs
    beta2_t_ *= p_.beta2;
    const float c1 = 1.0f - static_cast<float>(beta1_t_);
    const float c2 = 1.0f - static_cast<float>(beta2_t_);
    const auto n = static_cast<Eigen::Index>(m_.size());
    Eigen::Map<Eigen::ArrayXf> p(params, n), m(m_.data(), n), v(v_.data(), n);
    Eigen::Map<const Eigen::ArrayXf> g(grads, n);
    m = p_.beta1 * m + (1.0f - p_.beta1) * g;
    v = p_.beta2 * v + (1.0f - p_.beta2) * g.square();
    // std::sqrt, not Eigen's packet sqrt: under EIGEN_FAST_MATH that is
    // rsqrtps plus one Newton step, whose result differs between CPU vendors
    // (and emulators), which made training runs CPU-dependent.
    const float step = p_.lr / c1;
    for (Eigen::Index i = 0; i < n; ++i) p[i] -= step * m[i] / (std::sqrt(v[i] / c2) + p_.eps);
  }

  long steps() const { return t_; }
  const AdamParams& params() const { return p_; }
  void set_lr(float lr) { p_.lr = lr; }

 private:
  AdamParams p_;
  std::vector<float, Eigen::aligned_allocator<float>> m_, v_;  // see mlp.hpp: alignment
  long t_ = 0;
  double beta1_t_ = 1.0, beta2_t_ = 1.0;
};

}  // namespace imb::train
