#include "tools/train/mlp.hpp"

#include <cmath>
#include <stdexcept>

namespace imb::train {

namespace {
// Eigen sizes its matrix-product blocks from the CPU's cache sizes (cpuid),
// and the block depth sets the summation order: pin them so that products,
// and so whole training runs, are the same on every CPU.
bool pin_eigen_blocking() {
  Eigen::setCpuCacheSizes(32 * 1024, 1024 * 1024, 8 * 1024 * 1024);
  return true;
}
}  // namespace

std::vector<LayerSpec> mlp_shape(int in, const std::vector<int>& hidden, int out, Activation out_act) {
  std::vector<LayerSpec> l;
  int prev = in;
  for (int h : hidden) {
    l.push_back({prev, h, Activation::relu});
    prev = h;
  }
  l.push_back({prev, out, out_act});
  return l;
}

Mlp::Mlp(std::vector<LayerSpec> layers) : layers_(std::move(layers)) {
  static const bool pinned = pin_eigen_blocking();
  (void)pinned;
  if (layers_.empty()) throw std::invalid_argument("Mlp: no layers");
  std::size_t n = 0;
  for (std::size_t l = 0; l < layers_.size(); ++l) {
    if (layers_[l].in <= 0 || layers_[l].out <= 0) throw std::invalid_argument("Mlp: empty layer");
    if (l > 0 && layers_[l].in != layers_[l - 1].out)
      throw std::invalid_argument("Mlp: layer chain mismatch");
    auto pad = [](std::size_t x) { return (x + 15) / 16 * 16; };  // 16 floats = 64 bytes
    offsets_.push_back(n);
    n = pad(n + static_cast<std::size_t>(layers_[l].in) * layers_[l].out);
    bias_offsets_.push_back(n);
    n = pad(n + layers_[l].out);
  }
  params_.assign(n, 0.0f);
  grads_.assign(n, 0.0f);
  bind_views();
}

Mlp::Mlp(const Mlp& o)
    : layers_(o.layers_),
      offsets_(o.offsets_),
      bias_offsets_(o.bias_offsets_),
      params_(o.params_),
      grads_(o.grads_) {
  bind_views();
}

Mlp& Mlp::operator=(const Mlp& o) {
  if (this != &o) {
    layers_ = o.layers_;
    offsets_ = o.offsets_;
    bias_offsets_ = o.bias_offsets_;
    params_ = o.params_;
    grads_ = o.grads_;
    bind_views();
  }
  return *this;
}

void Mlp::bind_views() {
  act_.assign(layers_.size(), Matrix());
  delta_.assign(layers_.size(), Matrix());
  input_ = nullptr;
  int widest = 0;
  for (const auto& l : layers_) widest = std::max({widest, l.in, l.out});
  one_a_.resize(widest);
  one_b_.resize(widest);
}

void Mlp::init(std::mt19937_64& rng, float final_range) {
  for (std::size_t l = 0; l < layers_.size(); ++l) {
    const bool last = l + 1 == layers_.size();
    const float r = last ? final_range : 1.0f / std::sqrt(static_cast<float>(layers_[l].in));
    std::uniform_real_distribution<float> u(-r, r);
    auto w = weight(static_cast<int>(l));
    for (int j = 0; j < w.cols(); ++j)
      for (int i = 0; i < w.rows(); ++i) w(i, j) = u(rng);
    auto b = bias(static_cast<int>(l));
    for (int i = 0; i < b.size(); ++i) b[i] = u(rng);
  }
}

void Mlp::zero_grads() { std::fill(grads_.begin(), grads_.end(), 0.0f); }

MatrixMap Mlp::weight(int l) {
  return MatrixMap(params_.data() + offsets_[l], layers_[l].out, layers_[l].in);
}
VectorMap Mlp::bias(int l) {
  return VectorMap(params_.data() + bias_offsets_[l], layers_[l].out);
}
Eigen::Map<const Matrix> Mlp::weight(int l) const {
  return Eigen::Map<const Matrix>(params_.data() + offsets_[l], layers_[l].out, layers_[l].in);
}
Eigen::Map<const Vector> Mlp::bias(int l) const {
  return Eigen::Map<const Vector>(params_.data() + bias_offsets_[l], layers_[l].out);
}

const Matrix& Mlp::forward(const Matrix& x) {
  if (x.rows() != in_dim()) throw std::invalid_argument("Mlp::forward: input rows");
  input_ = &x;
  const Matrix* prev = &x;
  for (std::size_t l = 0; l < layers_.size(); ++l) {
    Matrix& a = act_[l];
    a.resize(layers_[l].out, x.cols());  // no-op when the batch size is unchanged
    // The GEMM accumulates onto the bias instead of onto zeros: one pass fewer,
    // and the same bits (its kernel adds the finished dot product to dst once).
    a.colwise() = bias(static_cast<int>(l));
    a.noalias() += weight(static_cast<int>(l)) * (*prev);
    switch (layers_[l].act) {
      case Activation::identity: break;
      case Activation::relu: a = a.cwiseMax(0.0f); break;
      case Activation::tanh: a = a.array().tanh().matrix(); break;
    }
    prev = &a;
  }
  return act_.back();
}

const Matrix& Mlp::backward(Matrix& d_out, bool want_param_grads, bool want_input_grad) {
  if (input_ == nullptr) throw std::logic_error("Mlp::backward before forward");
  Matrix* d = &d_out;  // d(loss)/d(post-activation output) of layer l
  for (int l = static_cast<int>(layers_.size()) - 1; l >= 0; --l) {
    const Matrix& a = act_[l];
    switch (layers_[l].act) {  // in place: d becomes d(loss)/d(pre-activation)
      case Activation::identity: break;
      case Activation::relu: *d = (a.array() > 0.0f).select(d->array(), 0.0f).matrix(); break;
      case Activation::tanh: d->array() *= 1.0f - a.array().square(); break;
    }
    const Matrix& x = l == 0 ? *input_ : act_[l - 1];
    if (want_param_grads) {
      MatrixMap gw(grads_.data() + offsets_[l], layers_[l].out, layers_[l].in);
      VectorMap gb(grads_.data() + bias_offsets_[l], layers_[l].out);
      gw.noalias() += (*d) * x.transpose();
      gb.noalias() += d->rowwise().sum();
    }
    if (l == 0 && !want_input_grad) break;
    Matrix& next = delta_[l];
    next.resize(layers_[l].in, d->cols());
    next.noalias() = weight(l).transpose() * (*d);
    d = &next;
  }
  static const Matrix kEmpty;
  return want_input_grad ? delta_[0] : kEmpty;
}

void Mlp::forward_one(const float* in, float* out) const {
  Vector* cur = &one_a_;
  Vector* nxt = &one_b_;
  const int n0 = in_dim();
  for (int i = 0; i < n0; ++i) (*cur)[i] = in[i];
  for (std::size_t l = 0; l < layers_.size(); ++l) {
    const int n_in = layers_[l].in, n_out = layers_[l].out;
    auto y = nxt->head(n_out);
    y.noalias() = weight(static_cast<int>(l)) * cur->head(n_in);
    y += bias(static_cast<int>(l));
    switch (layers_[l].act) {
      case Activation::identity: break;
      case Activation::relu: y = y.cwiseMax(0.0f); break;
      case Activation::tanh: y = y.array().tanh().matrix(); break;
    }
    std::swap(cur, nxt);
  }
  for (int i = 0; i < out_dim(); ++i) out[i] = (*cur)[i];
}

std::int64_t Mlp::macs_per_sample() const {
  std::int64_t m = 0;
  for (const auto& l : layers_) m += static_cast<std::int64_t>(l.in) * l.out;
  return m;
}

void soft_update(Mlp& target, const Mlp& source, float tau) {
  if (target.param_count() != source.param_count())
    throw std::invalid_argument("soft_update: shape mismatch");
  const auto n = static_cast<Eigen::Index>(target.param_count());
  Eigen::Map<Eigen::ArrayXf> t(target.params(), n);
  Eigen::Map<const Eigen::ArrayXf> s(source.params(), n);
  t = (1.0f - tau) * t + tau * s;
}

}  // namespace imb::train
