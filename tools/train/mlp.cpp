#include "tools/train/mlp.hpp"

#include <algorithm>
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
  begin_forward(x);
  forward_cols(0, x.cols());
  return act_.back();
}

void Mlp::begin_forward(const Matrix& x) {
  if (x.rows() != in_dim()) throw std::invalid_argument("Mlp::forward: input rows");
  input_ = &x;
  for (std::size_t l = 0; l < layers_.size(); ++l)
    act_[l].resize(layers_[l].out, x.cols());  // no-op when the batch size is unchanged
}

void Mlp::forward_cols(long c0, long n) {
  for (std::size_t l = 0; l < layers_.size(); ++l) {
    auto a = act_[l].middleCols(c0, n);
    const Matrix& prev = layer_input(static_cast<int>(l));
    // The GEMM accumulates onto the bias instead of onto zeros: one pass fewer,
    // and the same bits (its kernel adds the finished dot product to dst once).
    a.colwise() = bias(static_cast<int>(l));
    a.noalias() += weight(static_cast<int>(l)) * prev.middleCols(c0, n);
    switch (layers_[l].act) {
      case Activation::identity: break;
      case Activation::relu: a = a.cwiseMax(0.0f); break;
      case Activation::tanh: a = a.array().tanh().matrix(); break;
    }
  }
}

const Matrix& Mlp::backward(Matrix& d_out, bool want_param_grads, bool want_input_grad) {
  begin_backward(d_out, want_input_grad);
  backward_cols(0, d_out.cols());
  if (want_param_grads) {
    // Accumulates, as documented: param_grads sets its range, so add to a copy.
    const std::vector<float, Eigen::aligned_allocator<float>> before = grads_;
    for (const GradPart& part : grad_plan(1)) param_grads(part);
    for (std::size_t i = 0; i < grads_.size(); ++i) grads_[i] += before[i];
  }
  static const Matrix kEmpty;
  return want_input_grad ? delta_[0] : kEmpty;
}

void Mlp::begin_backward(Matrix& d_out, bool want_input_grad) {
  if (input_ == nullptr) throw std::logic_error("Mlp::backward before forward");
  d_out_ = &d_out;
  want_input_grad_ = want_input_grad;
  for (std::size_t l = want_input_grad ? 0 : 1; l < layers_.size(); ++l)
    delta_[l].resize(layers_[l].in, d_out.cols());
}

const Matrix& Mlp::layer_delta(int l) const {
  return l + 1 == static_cast<int>(layers_.size()) ? *d_out_ : delta_[static_cast<std::size_t>(l) + 1];
}

void Mlp::backward_cols(long c0, long n) {
  Matrix* d = d_out_;  // d(loss)/d(post-activation output) of layer l
  for (int l = static_cast<int>(layers_.size()) - 1; l >= 0; --l) {
    auto dl = d->middleCols(c0, n);
    const auto a = act_[l].middleCols(c0, n);
    switch (layers_[l].act) {  // in place: d becomes d(loss)/d(pre-activation)
      case Activation::identity: break;
      case Activation::relu: dl = (a.array() > 0.0f).select(dl.array(), 0.0f).matrix(); break;
      case Activation::tanh: dl.array() *= 1.0f - a.array().square(); break;
    }
    if (l == 0 && !want_input_grad_) break;
    Matrix& next = delta_[l];
    next.middleCols(c0, n).noalias() = weight(l).transpose() * dl;
    d = &next;
  }
}

const std::vector<Mlp::GradPart>& Mlp::grad_plan(int parts) {
  if (plan_parts_ == parts) return plan_;
  // Pieces in flat order; a weight piece is a run of whole columns whose
  // start is a multiple of 8 columns (the GEMM's register blocks) and of 16
  // floats (Adam's and the soft update's SIMD loops); its cost is its MACs.
  std::vector<GradPiece> pieces;
  std::vector<std::size_t> starts;
  std::vector<double> cost;
  for (std::size_t l = 0; l < layers_.size(); ++l) {
    const int in = layers_[l].in, out = layers_[l].out;
    const int grain = out % 2 == 0 ? 8 : 16;
    for (int c = 0; c < in; c += grain) {
      const int c1 = in - c < 2 * grain ? in : c + grain;  // no piece narrower than a grain
      pieces.push_back({static_cast<int>(l), false, c, c1});
      starts.push_back(offsets_[l] + static_cast<std::size_t>(c) * out);
      cost.push_back(static_cast<double>(c1 - c) * out);
      if (c1 == in) break;
    }
    pieces.push_back({static_cast<int>(l), true, 0, 0});
    starts.push_back(bias_offsets_[l]);
    cost.push_back(out);
  }
  double total = 0;
  for (double c : cost) total += c;
  plan_.assign(static_cast<std::size_t>(parts), GradPart{});
  std::size_t next = 0;
  double done = 0;
  for (int p = 0; p < parts; ++p) {
    GradPart& part = plan_[static_cast<std::size_t>(p)];
    part.begin = next < pieces.size() ? starts[next] : params_.size();
    const double target = total * (p + 1) / parts;
    // Take pieces while that brings the running cost closer to this part's share.
    while (next < pieces.size() && (p + 1 == parts || done + cost[next] / 2 <= target)) {
      part.pieces.push_back(pieces[next]);
      done += cost[next];
      ++next;
    }
    part.end = next < pieces.size() ? starts[next] : params_.size();
  }
  plan_parts_ = parts;
  return plan_;
}

void Mlp::param_grads(const GradPart& part) {
  std::fill(grads_.begin() + static_cast<std::ptrdiff_t>(part.begin),
            grads_.begin() + static_cast<std::ptrdiff_t>(part.end), 0.0f);
  for (const GradPiece& p : part.pieces) {
    const int l = p.layer;
    const Matrix& d = layer_delta(l);
    if (p.bias) {
      VectorMap gb(grads_.data() + bias_offsets_[l], layers_[l].out);
      gb.noalias() += d.rowwise().sum();
    } else {
      MatrixMap gw(grads_.data() + offsets_[l], layers_[l].out, layers_[l].in);
      gw.middleCols(p.c0, p.c1 - p.c0).noalias() += d * layer_input(l).middleRows(p.c0, p.c1 - p.c0).transpose();
    }
  }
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
  soft_update(target, source, tau, 0, target.param_count());
}

void soft_update(Mlp& target, const Mlp& source, float tau, std::size_t begin, std::size_t end) {
  if (target.param_count() != source.param_count() || end > target.param_count() || begin > end)
    throw std::invalid_argument("soft_update: shape mismatch");
  const auto n = static_cast<Eigen::Index>(end - begin);
  Eigen::Map<Eigen::ArrayXf> t(target.params() + begin, n);
  Eigen::Map<const Eigen::ArrayXf> s(source.params() + begin, n);
  t = (1.0f - tau) * t + tau * s;
}

}  // namespace imb::train
