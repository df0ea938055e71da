#pragma once
// Test-only blob builder: describes networks in plain vectors, encodes them
// byte for byte per docs/blob-format.md (independently of core's reader), and
// offers a simple quantizer so tests can craft valid and invalid blobs.
#include <cstddef>
#include <cstdint>
#include <random>
#include <span>
#include <string>
#include <vector>

#include "core/blob/blob_view.hpp"
#include "core/nn/activation.hpp"

namespace imbrt::test {

struct TestLayer {
  int in = 0, out = 0;
  Activation activation = Activation::identity;
  std::vector<float> weight, bias;  // float blobs: [out][in], [out]
  int weight_frac_bits = 0, output_frac_bits = 0;
  std::vector<std::int16_t> weight_q;  // fixed blobs
  std::vector<std::int32_t> bias_q;
};

struct TestNetwork {
  Role role = Role::actor;
  bool residual = false;
  int input_frac_bits = 0;
  std::vector<float> input_offset, input_scale, output_scale, output_offset;
  std::vector<TestLayer> layers;
  int input_dim() const { return layers.front().in; }
  int output_dim() const { return layers.back().out; }
};

struct TestBlob {
  // 1: packed (the byte-crafting tests' offsets assume it); 2: every array
  // padded to 8 bytes, int16 rows to a multiple of 4 values (docs/blob-format.md).
  int format_version = 1;
  NumberType number_type = NumberType::float32;
  std::string plant_id = "cartpole";
  std::uint32_t control_period_us = 20000;
  std::uint16_t bridge_horizon_steps = 5;
  float action_scale = 10.0f;
  std::string provenance = "tests/core builder";
  std::vector<float> ve_bound;  // written as given (the dimension is not checked here)
  std::vector<TestNetwork> networks;
};

using Bytes = std::vector<std::uint8_t>;

Bytes encode(const TestBlob& blob);
// Recomputes total_size (optional) and the CRC trailer after a test edits bytes.
void reseal(Bytes& bytes);
std::span<const std::byte> as_span(const Bytes& bytes);

// Offsets useful for crafting: where network record `index` starts.
std::size_t record_offset(const TestBlob& blob, int index);

struct LayerShape {
  int out;
  Activation activation;
};
// Random float network (He-style uniform init, small biases) with a
// non-trivial normalisation: physical_i in [lo_i, hi_i] maps to [-1, 1].
TestNetwork random_network(Role role, int input_dim, const std::vector<LayerShape>& shapes, bool residual,
                           std::mt19937_64& rng);

// Physical inputs uniform within the normalisation range ([-1, 1] normalised).
std::vector<float> random_physical_input(const TestNetwork& net, std::mt19937_64& rng);

// Double-precision reference: every layer's post-activation values (index 0 is
// the normalised input), and the physical forward pass of a float TestNetwork.
std::vector<std::vector<double>> reference_trace(const TestNetwork& net, const std::vector<float>& physical_in);
std::vector<double> reference_forward(const TestNetwork& net, const std::vector<float>& physical_in);

// Quantizes a float network to Fixed16: Q-formats chosen from the weights
// (with the accumulator headroom rule) and from calibration inputs.
TestNetwork quantize(const TestNetwork& net, const std::vector<std::vector<float>>& calibration);

// Cart-pole actor, VE and LQR-like fallback with random weights.
TestBlob cartpole_float_blob(std::uint64_t seed);
TestBlob cartpole_fixed_blob(std::uint64_t seed);  // quantize(cartpole_float_blob(seed))

}  // namespace imbrt::test
