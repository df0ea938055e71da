#pragma once
// Batched multilayer perceptron for training on the host (Eigen, float).
// Layout: activations are (features x batch) column-major, so a layer is one
// GEMM  Z = W X  with W (out x in). All parameters live in ONE contiguous
// buffer (per layer: W column-major, then b) and so do the gradients: Adam,
// soft target updates and gradient checks run over flat arrays.
// Every work matrix is allocated once per batch size and then reused.
// Determinism: every layer's W and b start on a 64-byte boundary of a
// 64-byte-aligned buffer. Eigen picks scalar or SIMD (FMA) paths by alignment,
// so a heap-dependent alignment would change rounding from run to run.
#include "core/nn/activation.hpp"
#include "core/nn/eigen.hpp"
#include <cstdint>
#include <random>
#include <vector>

namespace imb::train {

using imbrt::Activation;  // the blob's activation codes (core/nn/activation.hpp)

struct LayerSpec {
  int in = 0;
  int out = 0;
  Activation act = Activation::identity;
};

using Matrix = Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic>;  // column-major
using Vector = Eigen::Matrix<float, Eigen::Dynamic, 1>;
using MatrixMap = Eigen::Map<Matrix>;
using VectorMap = Eigen::Map<Vector>;

// Hidden layers ReLU, output activation given: in -> h1 -> ... -> out.
std::vector<LayerSpec> mlp_shape(int in, const std::vector<int>& hidden, int out, Activation out_act);

class Mlp {
 public:
  explicit Mlp(std::vector<LayerSpec> layers);
  Mlp(const Mlp& other);
  Mlp& operator=(const Mlp& other);

  // Fan-in uniform init U(-1/sqrt(in), 1/sqrt(in)) for hidden layers, and a
  // small uniform U(-final_range, final_range) for the output layer (Lillicrap
  // et al.: outputs start near zero, so early actions and Q-values are small).
  void init(std::mt19937_64& rng, float final_range);

  int in_dim() const { return layers_.front().in; }
  int out_dim() const { return layers_.back().out; }
  const std::vector<LayerSpec>& layers() const { return layers_; }
  std::size_t param_count() const { return params_.size(); }
  float* params() { return params_.data(); }
  const float* params() const { return params_.data(); }
  float* grads() { return grads_.data(); }
  const float* grads() const { return grads_.data(); }
  void zero_grads();

  // Weight (out x in, column-major) and bias views of layer l.
  MatrixMap weight(int l);
  VectorMap bias(int l);
  Eigen::Map<const Matrix> weight(int l) const;
  Eigen::Map<const Vector> bias(int l) const;

  // Batched forward; keeps the activations for backward(). Returns the output
  // (out x batch); valid until the next forward().
  const Matrix& forward(const Matrix& x);
  // Backward from d(loss)/d(output) of the last forward(); ACCUMULATES the
  // parameter gradients into grads() when want_param_grads, and returns
  // d(loss)/d(input) (in x batch) when want_input_grad (else an empty ref).
  // d_out is consumed (used as scratch).
  const Matrix& backward(Matrix& d_out, bool want_param_grads, bool want_input_grad);

  // The same passes in parts for a WorkerPool (worker_pool.hpp): forward()
  // is begin_forward(x) then forward_cols over every column, and backward()
  // is begin_backward, backward_cols over every column, then param_grads for
  // every part of grad_plan(). Each part owns its output elements and computes
  // each of them in the order one thread would: column shares on boundaries of
  // kColumnGrain (a batch column is independent of the others in forward and
  // delta passes), and parameter gradients split by weight columns (each one a
  // full sum over the batch). begin_* size the work matrices: call them first,
  // on one thread.
  static constexpr long kColumnGrain = 16;   // 64 bytes of a one-row matrix
  static constexpr long kMinColumnShare = 32;  // smaller shares would take another Eigen path
  void begin_forward(const Matrix& x);
  void forward_cols(long c0, long n);
  const Matrix& output() const { return act_.back(); }
  void begin_backward(Matrix& d_out, bool want_input_grad);
  void backward_cols(long c0, long n);
  const Matrix& input_grad() const { return delta_[0]; }  // after backward_cols with want_input_grad

  // One part's parameters: the flat range [begin, end) (64-byte boundaries,
  // padding included) and the gradient pieces that fill it.
  struct GradPiece {
    int layer = 0;
    bool bias = false;
    int c0 = 0, c1 = 0;  // weight columns (bias: unused)
  };
  struct GradPart {
    std::size_t begin = 0, end = 0;
    std::vector<GradPiece> pieces;
  };
  // The parameters split into `parts` contiguous parts of about equal
  // gradient work; cached per part count (call on one thread before use).
  const std::vector<GradPart>& grad_plan(int parts);
  // Sets grads() on the part's range: zero, then the sums of the last backward.
  void param_grads(const GradPart& part);

  // One sample, no state kept (acting, simulated rollouts).
  void forward_one(const float* in, float* out) const;

  // Number of multiply-accumulates of one forward pass per sample.
  std::int64_t macs_per_sample() const;

 private:
  void bind_views();
  std::vector<LayerSpec> layers_;
  std::vector<std::size_t> offsets_;       // start of each layer's W in params_
  std::vector<std::size_t> bias_offsets_;  // start of each layer's b in params_
  std::vector<float, Eigen::aligned_allocator<float>> params_, grads_;
  const Matrix* input_ = nullptr;     // input of the last forward()
  std::vector<Matrix> act_;           // post-activation output of each layer
  std::vector<Matrix> delta_;         // d(loss)/d(pre-activation input) of each layer
  Matrix* d_out_ = nullptr;           // d(loss)/d(output) of the current backward
  bool want_input_grad_ = false;
  std::vector<GradPart> plan_;        // grad_plan's cache
  int plan_parts_ = 0;
  const Matrix& layer_input(int l) const { return l == 0 ? *input_ : act_[l - 1]; }
  const Matrix& layer_delta(int l) const;  // d(loss)/d(pre-activation) of layer l
  mutable Vector one_a_, one_b_;      // single-sample scratch
};

// target <- (1 - tau) target + tau source  (Polyak averaging), same shapes.
void soft_update(Mlp& target, const Mlp& source, float tau);
// The same on the flat parameter range [begin, end) only (16-float boundaries: same bits).
void soft_update(Mlp& target, const Mlp& source, float tau, std::size_t begin, std::size_t end);

}  // namespace imb::train
