#pragma once
// Host-side, heap-backed description of a blob's contents: what the trainer
// produces and what `imb blob` tools read and write. Encoding and decoding
// follow docs/blob-format.md; decoding goes through core's BlobReader so that
// host and runtime can never disagree about what a valid blob is.
#include <array>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "core/blob/format.hpp"

namespace imb {

// Roles, activations and number types are core's (core/blob/format.hpp,
// core/nn/activation.hpp): the host speaks the wire types directly.
using imbrt::Activation;
using imbrt::NumberType;
using imbrt::Role;

struct HostLayer {
  int in = 0;
  int out = 0;
  Activation activation = Activation::identity;
  std::vector<float> weight;  // out × in, row-major (all inputs of output 0 first)
  std::vector<float> bias;    // out
  // Fixed point only (number_type == fixed16): Q-formats and integer payload.
  int weight_frac_bits = 0;
  int output_frac_bits = 0;
  std::vector<std::int16_t> weight_q;  // out × in
  std::vector<std::int32_t> bias_q;    // out
};

struct HostNetwork {
  Role role = Role::actor;
  bool residual = false;  // physical output = input[0:out] + f(input)
  int input_frac_bits = 0;
  std::vector<float> input_offset, input_scale;    // input_dim each
  std::vector<float> output_scale, output_offset;  // output_dim each
  std::vector<HostLayer> layers;
  int input_dim() const { return layers.empty() ? 0 : layers.front().in; }
  int output_dim() const { return layers.empty() ? 0 : layers.back().out; }
};

struct HostBlob {
  NumberType number_type = NumberType::float32;
  std::string plant_id;                // a registered plant's (tools/plants/); the encoder refuses none
  std::uint32_t control_period_us = 0;  // the plant's; 0 = not carried
  std::uint16_t bridge_horizon_steps = 0;
  float action_scale = 10.0f;
  std::string provenance;
  // The VE's calibrated one-step error bound per output (state) dimension,
  // physical units; empty = none (docs/blob-format.md, "VE error bound").
  std::vector<float> ve_bound;
  std::vector<HostNetwork> networks;
  const HostNetwork* find(Role r) const {
    for (const auto& n : networks)
      if (n.role == r) return &n;
    return nullptr;
  }
};

// The linear state-feedback fallback (role fallback, state -> 1 identity):
// action = weights · state, in physical units (no normalisation).
inline HostNetwork linear_fallback_network(std::span<const float> weights) {
  const int n = static_cast<int>(weights.size());
  HostNetwork fb;
  fb.role = Role::fallback;
  HostLayer gains;
  gains.in = n;
  gains.out = 1;
  gains.activation = Activation::identity;
  gains.weight.assign(weights.begin(), weights.end());
  gains.bias = {0.0f};
  fb.layers.push_back(std::move(gains));
  fb.input_offset.assign(n, 0.0f);
  fb.input_scale.assign(n, 1.0f);
  fb.output_scale = {1.0f};
  fb.output_offset = {0.0f};
  return fb;
}

}  // namespace imb
