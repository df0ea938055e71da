#include "tools/blob/quantizer.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <random>
#include <stdexcept>

#include "tools/blob/host_forward.hpp"
#include "sim/det_math.hpp"

namespace imb {
namespace {

constexpr std::int64_t kInt16Max = 32767;
constexpr std::int64_t kAccLimit = std::int64_t{1} << 31;

// Uniform in [-1, 1] from raw bits, identical on every standard library.
double uniform_pm1(std::mt19937_64& rng) {
  return 2.0 * static_cast<double>(rng() >> 11) * 0x1.0p-53 - 1.0;
}

std::int64_t round_scaled(double v, int frac) { return std::llround(std::ldexp(v, frac)); }

// Weight Q-format for one layer, and its integer payload. Starts from the
// format max|w| allows and lowers it until every row passes the overflow rule.
void quantize_layer(const HostLayer& f, int in_frac, HostLayer& q) {
  float max_w = 0.0f;
  for (float w : f.weight) max_w = std::max(max_w, std::fabs(w));
  for (int wf = frac_bits_for(max_w); wf >= 0; --wf) {
    const int acc_frac = in_frac + wf;
    bool fits = true;
    q.weight_q.assign(f.weight.size(), 0);
    q.bias_q.assign(f.bias.size(), 0);
    for (int o = 0; o < f.out && fits; ++o) {
      const std::int64_t b = round_scaled(f.bias[static_cast<std::size_t>(o)], acc_frac);
      std::int64_t bound = std::llabs(b);
      for (int i = 0; i < f.in; ++i) {
        const auto k = static_cast<std::size_t>(o * f.in + i);
        const std::int64_t w = std::clamp<std::int64_t>(round_scaled(f.weight[k], wf), -kInt16Max, kInt16Max);
        q.weight_q[k] = static_cast<std::int16_t>(w);
        bound += std::llabs(w) * kInt16Max;
      }
      if (bound >= kAccLimit) fits = false;
      q.bias_q[static_cast<std::size_t>(o)] = static_cast<std::int32_t>(b);
    }
    if (fits) {
      q.weight_frac_bits = wf;
      for (std::size_t k = 0; k < q.weight.size(); ++k)
        q.weight[k] = static_cast<float>(std::ldexp(q.weight_q[k], -wf));
      for (std::size_t o = 0; o < q.bias.size(); ++o)
        q.bias[o] = static_cast<float>(std::ldexp(q.bias_q[o], -acc_frac));
      return;
    }
  }
  throw std::invalid_argument("quantize: a layer cannot satisfy the int32 overflow rule even "
                              "with 0 weight frac bits (weights or bias too large)");
}

float needed_range(Activation act, float max_pos, float max_neg) {
  switch (act) {
    case Activation::relu: return max_pos;  // negatives saturate, then become 0
    case Activation::tanh: return static_cast<decltype(max_pos)>(det::tanh(std::max(max_pos, max_neg)));
    case Activation::identity: break;
  }
  return std::max(max_pos, max_neg);
}

HostNetwork quantize_network(const HostNetwork& f, const InputRows& inputs, int headroom_bits) {
  if (inputs.empty()) throw std::invalid_argument("quantize: empty calibration set");
  float max_in = 0.0f;
  std::vector<float> max_pos(f.layers.size(), 0.0f), max_neg(f.layers.size(), 0.0f);
  for (const auto& row : inputs) {
    const ForwardTrace t = host_forward(f, row);
    for (float v : t.normalised_input) max_in = std::max(max_in, std::fabs(v));
    for (std::size_t k = 0; k < f.layers.size(); ++k)
      for (float v : t.pre_activation[k]) {
        max_pos[k] = std::max(max_pos[k], v);
        max_neg[k] = std::max(max_neg[k], -v);
      }
  }
  HostNetwork q = f;
  auto with_headroom = [headroom_bits](int frac) { return std::max(0, frac - headroom_bits); };
  q.input_frac_bits = with_headroom(frac_bits_for(max_in));
  int in_frac = q.input_frac_bits;
  for (std::size_t k = 0; k < f.layers.size(); ++k) {
    quantize_layer(f.layers[k], in_frac, q.layers[k]);
    const int frac = frac_bits_for(needed_range(f.layers[k].activation, max_pos[k], max_neg[k]));
    // tanh's output is bounded by 1 whatever the input: no headroom needed.
    q.layers[k].output_frac_bits = f.layers[k].activation == Activation::tanh ? frac : with_headroom(frac);
    in_frac = q.layers[k].output_frac_bits;
  }
  return q;
}

}  // namespace

int frac_bits_for(float max_abs) {
  if (!(max_abs > 0.0f)) return 15;
  const double limit = static_cast<double>(kInt16Max) / static_cast<double>(max_abs);
  if (limit < 1.0) return 0;  // values beyond int16 even at Q0: saturate
  return std::min(15, static_cast<int>(std::floor(std::log2(limit))));
}

InputRows calibration_inputs(const HostNetwork& net, const CsvTable* csv, int samples,
                             std::uint64_t seed) {
  const int dim = net.input_dim();
  std::mt19937_64 rng(seed);
  auto draw = [&](int i) {
    const auto k = static_cast<std::size_t>(i);
    return static_cast<float>(net.input_offset[k] + uniform_pm1(rng) / net.input_scale[k]);
  };
  InputRows rows;
  const std::size_t n = csv ? csv->rows.size() : static_cast<std::size_t>(std::max(samples, 0));
  rows.reserve(n);
  for (std::size_t r = 0; r < n; ++r) {
    std::vector<float> row(static_cast<std::size_t>(dim));
    for (int i = 0; i < dim; ++i)
      row[static_cast<std::size_t>(i)] =
          (csv && i < csv->columns) ? csv->rows[r][static_cast<std::size_t>(i)] : draw(i);
    rows.push_back(std::move(row));
  }
  return rows;
}

HostBlob quantize_blob(const HostBlob& float_blob, const std::vector<InputRows>& calibration,
                       int headroom_bits) {
  if (headroom_bits < 0 || headroom_bits > 15) throw std::invalid_argument("quantize: headroom bits must be 0..15");
  if (float_blob.number_type != NumberType::float32)
    throw std::invalid_argument("input blob is already fixed point (number_type fixed16); "
                                "quantize needs a float32 blob");
  if (calibration.size() != float_blob.networks.size())
    throw std::invalid_argument("quantize: one calibration set per network is required");
  HostBlob q = float_blob;
  q.number_type = NumberType::fixed16;
  for (std::size_t i = 0; i < q.networks.size(); ++i)
    q.networks[i] = quantize_network(float_blob.networks[i], calibration[i], headroom_bits);
  return q;
}

}  // namespace imb
