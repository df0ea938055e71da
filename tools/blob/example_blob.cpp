#include "tools/blob/example_blob.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "tools/blob/plant_shapes.hpp"
#include "tools/plants/lqr_fallback.hpp"
#include "tools/plants/plant_dispatch.hpp"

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

// The network of `shape` with seeded weights; the last layer at `last_gain`.
HostNetwork random_network(SeededUniform& uni, Role role, const NetworkShape& shape, float last_gain) {
  HostNetwork n;
  n.role = role;
  n.residual = shape.residual;
  for (std::size_t i = 0; i < shape.layers.size(); ++i) {
    const LayerShape& l = shape.layers[i];
    n.layers.push_back(random_layer(uni, l.in, l.out, l.activation, i + 1 == shape.layers.size() ? last_gain : 1.0f));
  }
  return n;
}

// What normalises the example: the task's example values, else its defaults.
struct ExampleScales {
  std::vector<float> state_range, fallback_gains, ve_output_scale;
};

template <class P>
ExampleScales example_scales() {
  using Task = typename P::Task;
  ExampleScales e;
  if constexpr (requires { Task::kExampleStateRange; Task::kExampleFallbackGains; Task::kExampleVeOutputScale; }) {
    e.state_range.assign(Task::kExampleStateRange.begin(), Task::kExampleStateRange.end());
    e.fallback_gains.assign(Task::kExampleFallbackGains.begin(), Task::kExampleFallbackGains.end());
    e.ve_output_scale.assign(Task::kExampleVeOutputScale.begin(), Task::kExampleVeOutputScale.end());
  } else {
    e.state_range.assign(Task::kDefaultObsScale.begin(), Task::kDefaultObsScale.end());
    for (double w : plants::default_lqr_fallback_weights<P>()) e.fallback_gains.push_back(static_cast<float>(w));
    for (float d : Task::kDefaultDeltaScale) e.ve_output_scale.push_back(1.0f / d);
  }
  return e;
}

}  // namespace

HostBlob make_example_blob(std::uint64_t seed, std::string_view plant_id) {
  const PlantShapes shapes = plant_runtime_shapes(plant_id);
  const ExampleScales scales = plants::visit_plant(plant_id, []<class P>() { return example_scales<P>(); });
  SeededUniform uni(seed);
  HostBlob blob;
  blob.number_type = NumberType::float32;
  blob.plant_id = std::string(shapes.identity.plant_id);
  blob.control_period_us = shapes.identity.control_period_us;
  blob.bridge_horizon_steps = 10;
  blob.action_scale = shapes.action_scale;
  blob.provenance = "imb blob example seed=" + std::to_string(seed) + " (random weights, untrained)";

  HostNetwork actor = random_network(uni, Role::actor, shapes.actor, 1.0f);
  for (float r : scales.state_range) {
    actor.input_offset.push_back(0.0f);
    actor.input_scale.push_back(1.0f / r);
  }
  actor.output_scale = {1.0f};
  actor.output_offset = {0.0f};

  // VE predicts the per-step change of state; output_scale is a typical
  // |Δs| over one step, so f(input) stays O(1).
  HostNetwork ve = random_network(uni, Role::ve, shapes.ve, 0.5f);
  for (float r : scales.state_range) {
    ve.input_offset.push_back(0.0f);
    ve.input_scale.push_back(1.0f / r);
  }
  ve.input_offset.push_back(0.0f);
  ve.input_scale.push_back(1.0f);  // action is already in [-1, 1]
  ve.output_scale = scales.ve_output_scale;
  ve.output_offset.assign(scales.ve_output_scale.size(), 0.0f);

  HostNetwork fallback = linear_fallback_network(scales.fallback_gains);

  blob.networks = {std::move(actor), std::move(ve), std::move(fallback)};
  return blob;
}

HostBlob make_example_blob(std::uint64_t seed) { return make_example_blob(seed, plants::default_plant_id()); }

}  // namespace imb
