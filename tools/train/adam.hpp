#pragma once
// Adam (Kingma & Ba 2015) over a flat parameter buffer, with bias correction:
//   m <- b1 m + (1-b1) g;  v <- b2 v + (1-b2) g^2
//   p <- p - lr * (m / (1-b1^t)) / (sqrt(v / (1-b2^t)) + eps)
#include "core/nn/eigen.hpp"
#include <cmath>
#include <cstddef>
#include <vector>
#if defined(__AVX__)
#include <immintrin.h>
#endif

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
    begin_step();
    step_range(params, grads, 0, m_.size());
  }

  // step() in parts (worker_pool.hpp): begin_step() once, then step_range
  // over ranges that cover the parameters; any split on 16-float boundaries
  // gives step()'s bits (each element's update is its own, and the SIMD loops
  // see the same alignment).
  void begin_step() {
    ++t_;
    beta1_t_ *= p_.beta1;  // running beta^t: libm's pow differs between CPUs
    beta2_t_ *= p_.beta2;
  }
  void step_range(float* params, const float* grads, std::size_t begin, std::size_t end) {
    const float c1 = 1.0f - static_cast<float>(beta1_t_);
    const float c2 = 1.0f - static_cast<float>(beta2_t_);
    const auto n = static_cast<Eigen::Index>(end - begin);
    Eigen::Map<Eigen::ArrayXf> m(m_.data() + begin, n), v(v_.data() + begin, n);
    Eigen::Map<const Eigen::ArrayXf> g(grads + begin, n);
    m = p_.beta1 * m + (1.0f - p_.beta1) * g;
    v = p_.beta2 * v + (1.0f - p_.beta2) * g.square();
    apply(params, p_.lr / c1, c2, begin, end);
  }

  long steps() const { return t_; }
  const AdamParams& params() const { return p_; }
  void set_lr(float lr) { p_.lr = lr; }

 private:
  // p <- p - step * m / (sqrt(v / c2) + eps), elementwise. Only correctly
  // rounded operations (div, sqrt, add, mul, sub), so the AVX and the scalar
  // loop give the same bits on every CPU (builds without AVX run the scalar
  // one). Not Eigen's packet sqrt: under EIGEN_FAST_MATH that is rsqrtps plus
  // a Newton step, whose result differs between CPU vendors (and emulators),
  // which made training CPU-dependent.
  void apply(float* params, float step, float c2, std::size_t begin, std::size_t end) const {
    const float* m = m_.data();
    const float* v = v_.data();
    const auto n = static_cast<Eigen::Index>(end);
    auto i = static_cast<Eigen::Index>(begin);
#if defined(__AVX__)
    const __m256 step8 = _mm256_set1_ps(step), c2_8 = _mm256_set1_ps(c2), eps8 = _mm256_set1_ps(p_.eps);
    for (; i + 8 <= n; i += 8) {
      const __m256 denom = _mm256_add_ps(_mm256_sqrt_ps(_mm256_div_ps(_mm256_loadu_ps(v + i), c2_8)), eps8);
      const __m256 delta = _mm256_div_ps(_mm256_mul_ps(step8, _mm256_loadu_ps(m + i)), denom);
      _mm256_storeu_ps(params + i, _mm256_sub_ps(_mm256_loadu_ps(params + i), delta));
    }
#endif
    for (; i < n; ++i) params[i] -= step * m[i] / (std::sqrt(v[i] / c2) + p_.eps);
  }

  AdamParams p_;
  std::vector<float, Eigen::aligned_allocator<float>> m_, v_;  // see mlp.hpp: alignment
  long t_ = 0;
  double beta1_t_ = 1.0, beta2_t_ = 1.0;
};

}  // namespace imb::train
