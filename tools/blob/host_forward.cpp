#include "tools/blob/host_forward.hpp"

#include <cmath>
#include <stdexcept>

#include "sim/det_math.hpp"

namespace imb {

float apply_activation(Activation act, float v) {
  switch (act) {
    case Activation::relu: return v > 0.0f ? v : 0.0f;
    case Activation::tanh: return static_cast<decltype(v)>(det::tanh(v));
    case Activation::identity: break;
  }
  return v;
}

ForwardTrace host_forward(const HostNetwork& net, std::span<const float> physical_in) {
  const auto in_dim = static_cast<std::size_t>(net.input_dim());
  if (physical_in.size() != in_dim) throw std::invalid_argument("host_forward: input size mismatch");
  ForwardTrace t;
  t.normalised_input.resize(in_dim);
  for (std::size_t i = 0; i < in_dim; ++i)
    t.normalised_input[i] = (physical_in[i] - net.input_offset[i]) * net.input_scale[i];
  std::vector<float> x = t.normalised_input;
  for (const HostLayer& l : net.layers) {
    std::vector<float> pre(static_cast<std::size_t>(l.out));
    for (int o = 0; o < l.out; ++o) {
      float acc = l.bias[static_cast<std::size_t>(o)];
      for (int i = 0; i < l.in; ++i)
        acc += l.weight[static_cast<std::size_t>(o * l.in + i)] * x[static_cast<std::size_t>(i)];
      pre[static_cast<std::size_t>(o)] = acc;
    }
    x.resize(pre.size());
    for (std::size_t o = 0; o < pre.size(); ++o) x[o] = apply_activation(l.activation, pre[o]);
    t.pre_activation.push_back(std::move(pre));
  }
  const auto out_dim = static_cast<std::size_t>(net.output_dim());
  t.physical_output.resize(out_dim);
  for (std::size_t j = 0; j < out_dim; ++j) {
    t.physical_output[j] = x[j] * net.output_scale[j] + net.output_offset[j];
    if (net.residual) t.physical_output[j] += physical_in[j];
  }
  return t;
}

}  // namespace imb
