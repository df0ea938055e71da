#pragma once
// Host-side, heap-backed description of a blob's contents: what the trainer
// produces and what `imb blob` tools read and write. Encoding and decoding
// follow docs/blob-format.md; decoding goes through core's BlobReader so that
// host and runtime can never disagree about what a valid blob is.
#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace imb {

enum class NetworkRole : std::uint8_t { actor = 1, ve = 2, fallback = 3, critic = 4 };
enum class LayerActivation : std::uint8_t { identity = 0, relu = 1, tanh = 2 };
enum class NumberType : std::uint8_t { float32 = 0, fixed16 = 1 };

constexpr const char* to_string(NetworkRole r) {
  switch (r) {
    case NetworkRole::actor: return "actor";
    case NetworkRole::ve: return "ve";
    case NetworkRole::fallback: return "fallback";
    case NetworkRole::critic: return "critic";
  }
  return "?";
}

struct HostLayer {
  int in = 0;
  int out = 0;
  LayerActivation activation = LayerActivation::identity;
  std::vector<float> weight;  // out × in, row-major (all inputs of output 0 first)
  std::vector<float> bias;    // out
  // Fixed point only (number_type == fixed16): Q-formats and integer payload.
  int weight_frac_bits = 0;
  int output_frac_bits = 0;
  std::vector<std::int16_t> weight_q;  // out × in
  std::vector<std::int32_t> bias_q;    // out
};

struct HostNetwork {
  NetworkRole role = NetworkRole::actor;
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
  std::string plant_id = "cartpole";
  std::uint32_t control_period_us = 20000;
  std::uint16_t bridge_horizon_steps = 0;
  float action_scale = 10.0f;
  std::string provenance;
  std::vector<HostNetwork> networks;
  const HostNetwork* find(NetworkRole r) const {
    for (const auto& n : networks)
      if (n.role == r) return &n;
    return nullptr;
  }
};

// The linear state-feedback fallback (role fallback, 4 -> 1 identity):
// action = weights · state, in physical units (no normalisation).
inline HostNetwork linear_fallback_network(const std::array<float, 4>& weights) {
  HostNetwork fb;
  fb.role = NetworkRole::fallback;
  HostLayer gains;
  gains.in = 4;
  gains.out = 1;
  gains.activation = LayerActivation::identity;
  gains.weight.assign(weights.begin(), weights.end());
  gains.bias = {0.0f};
  fb.layers.push_back(std::move(gains));
  fb.input_offset.assign(4, 0.0f);
  fb.input_scale.assign(4, 1.0f);
  fb.output_scale = {1.0f};
  fb.output_offset = {0.0f};
  return fb;
}

}  // namespace imb
