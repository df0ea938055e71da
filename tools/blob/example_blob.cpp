#include "tools/blob/example_blob.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <random>
#include <string>

namespace imb {
namespace {

// Uniform in [-a, a) from raw mt19937_64 bits: std::uniform_real_distribution
// is implementation-defined, this is bit-identical everywhere.
class SeededUniform {
 public:
  explicit SeededUniform(std::uint64_t seed) : rng_(seed) {}
  float operator()(float a) {
    const double u = static_cast<double>(rng_() >> 11) * 0x1.0p-53;  // [0, 1)
    return static_cast<float>((2.0 * u - 1.0) * a);
  }

 private:
  std::mt19937_64 rng_;
};

HostLayer random_layer(SeededUniform& uni, int in, int out, Activation act, float gain) {
  HostLayer l;
  l.in = in;
  l.out = out;
  l.activation = act;
  const float limit = gain * std::sqrt(6.0f / static_cast<float>(in + out));  // Glorot-uniform
  l.weight.resize(static_cast<std::size_t>(in) * static_cast<std::size_t>(out));
  for (float& w : l.weight) w = uni(limit);
  l.bias.resize(static_cast<std::size_t>(out));
  for (float& b : l.bias) b = uni(0.05f);
  return l;
}

HostNetwork mlp(SeededUniform& uni, Role role, int in, int out, Activation last,
                float last_gain) {
  HostNetwork n;
  n.role = role;
  n.layers.push_back(random_layer(uni, in, 64, Activation::relu, 1.0f));
  n.layers.push_back(random_layer(uni, 64, 64, Activation::relu, 1.0f));
  n.layers.push_back(random_layer(uni, 64, out, last, last_gain));
  return n;
}

}  // namespace

HostBlob make_example_blob(std::uint64_t seed) {
  SeededUniform uni(seed);
  HostBlob blob;
  blob.number_type = NumberType::float32;
  blob.plant_id = "cartpole";
  blob.control_period_us = imbrt::cartpole::Profile::kControlPeriodUs;
  blob.bridge_horizon_steps = 10;
  blob.action_scale = 10.0f;
  blob.provenance = "imb blob example seed=" + std::to_string(seed) + " (random weights, untrained)";

  HostNetwork actor = mlp(uni, Role::actor, 4, 1, Activation::tanh, 1.0f);
  for (float r : kExampleStateRange) {
    actor.input_offset.push_back(0.0f);
    actor.input_scale.push_back(1.0f / r);
  }
  actor.output_scale = {1.0f};
  actor.output_offset = {0.0f};

  // VE predicts the per-step change of state; output_scale is a typical
  // |Δs| over one 20 ms step, so f(input) stays O(1).
  HostNetwork ve = mlp(uni, Role::ve, 5, 4, Activation::identity, 0.5f);
  ve.residual = true;
  for (float r : kExampleStateRange) {
    ve.input_offset.push_back(0.0f);
    ve.input_scale.push_back(1.0f / r);
  }
  ve.input_offset.push_back(0.0f);
  ve.input_scale.push_back(1.0f);  // action is already in [-1, 1]
  ve.output_scale = {0.06f, 0.2f, 0.06f, 0.3f};
  ve.output_offset = {0.0f, 0.0f, 0.0f, 0.0f};

  std::array<float, 4> gains{};
  std::copy(std::begin(kExampleFallbackGains), std::end(kExampleFallbackGains), gains.begin());
  HostNetwork fallback = linear_fallback_network(gains);

  blob.networks = {std::move(actor), std::move(ve), std::move(fallback)};
  return blob;
}

}  // namespace imb
