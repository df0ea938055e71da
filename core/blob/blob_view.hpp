#pragma once
// What parse_blob yields: decoded header/metadata fields and views (spans)
// into the caller's buffer. The buffer must outlive the view.
#include <array>
#include <cstddef>
#include <cstdint>
#include <span>

#include "core/blob/format.hpp"
#include "core/nn/activation.hpp"

namespace imbrt {

struct LayerView {
  int in = 0;
  int out = 0;
  Activation activation = Activation::identity;
  int weight_frac_bits = 0;  // fixed point only
  int output_frac_bits = 0;  // fixed point only
  int row_stride = 0;         // values per stored row: in, or more (v2 fixed16 zero padding)
  std::span<const std::byte> weight;  // [out][row_stride], f32 or i16
  std::span<const std::byte> bias;    // [out], f32 or i32
};

struct NetworkView {
  std::uint16_t format_version = 0;  // the blob's: v2 may be viewed in place, v1 only copied
  Role role = Role::actor;
  bool residual = false;
  int input_frac_bits = 0;  // fixed point only
  int input_dim = 0;
  int output_dim = 0;
  int layer_count = 0;
  std::array<LayerView, kMaxLayers> layers{};
  std::span<const std::byte> input_offset;   // f32[input_dim]
  std::span<const std::byte> input_scale;    // f32[input_dim]
  std::span<const std::byte> output_scale;   // f32[output_dim]
  std::span<const std::byte> output_offset;  // f32[output_dim]
};

struct BlobMetadata {
  std::array<char, blob::metadata::kPlantIdSize> plant_id{};  // NUL-padded, may be full
  std::uint32_t control_period_us = 0;
  std::uint16_t bridge_horizon_steps = 0;
  float action_scale = 0.0f;
  std::array<char, blob::metadata::kProvenanceSize> provenance{};  // NUL-padded, may be full
  // The VE's calibrated one-step error bound per state dimension, physical
  // units; 0 entries = no calibration (blobs without one: ve_bound_dim 0).
  std::uint16_t ve_bound_dim = 0;
  std::array<float, blob::kMaxVeBoundDim> ve_bound{};
};

// Header and metadata of a validated blob (validate_blob).
struct BlobSummary {
  std::uint16_t format_version = 0;
  NumberType number_type = NumberType::float32;
  int network_count = 0;
  BlobMetadata metadata{};
};

// A summary plus a view of every network (parse_blob).
struct BlobView : BlobSummary {
  std::array<NetworkView, kMaxNetworks> networks{};

  const NetworkView* find(Role role) const {
    for (int i = 0; i < network_count; ++i)
      if (networks[i].role == role) return &networks[i];
    return nullptr;
  }
};

}  // namespace imbrt
