// decode_blob: bytes -> HostBlob, validated by core's reader (one parser for
// host and runtime); this file only copies the views out into heap vectors.
#include <cmath>
#include <cstring>

#include "core/blob/blob_reader.hpp"
#include "core/base/byte_io.hpp"
#include "tools/blob/blob_codec.hpp"

namespace imb {
namespace {

std::vector<float> floats(std::span<const std::byte> b) {
  std::vector<float> v(b.size() / 4);
  for (std::size_t i = 0; i < v.size(); ++i) v[i] = imbrt::le::f32_at(b, i);
  return v;
}

std::string text(const char* field, std::size_t size) {
  return std::string(field, strnlen(field, size));
}

HostLayer copy_layer(const imbrt::LayerView& lv, bool fixed, int in_frac) {
  HostLayer l;
  l.in = lv.in;
  l.out = lv.out;
  l.activation = lv.activation;
  if (!fixed) {
    l.weight = floats(lv.weight);
    l.bias = floats(lv.bias);
    return l;
  }
  l.weight_frac_bits = lv.weight_frac_bits;
  l.output_frac_bits = lv.output_frac_bits;
  l.weight_q.resize(static_cast<std::size_t>(lv.in) * lv.out);
  l.bias_q.resize(lv.bias.size() / 4);
  l.weight.resize(l.weight_q.size());
  l.bias.resize(l.bias_q.size());
  for (std::size_t i = 0; i < l.weight_q.size(); ++i) {
    const std::size_t row = i / lv.in, col = i % lv.in;  // stored rows may be padded (v2)
    l.weight_q[i] = imbrt::le::i16_at(lv.weight, row * lv.row_stride + col);
    l.weight[i] = static_cast<float>(std::ldexp(l.weight_q[i], -l.weight_frac_bits));
  }
  for (std::size_t i = 0; i < l.bias_q.size(); ++i) {
    l.bias_q[i] = imbrt::le::i32_at(lv.bias, i);
    l.bias[i] = static_cast<float>(std::ldexp(l.bias_q[i], -(in_frac + l.weight_frac_bits)));
  }
  return l;
}

}  // namespace

imbrt::Status decode_blob(std::span<const std::uint8_t> bytes, HostBlob& out) {
  imbrt::BlobView view;
  const imbrt::Status st = imbrt::parse_blob(std::as_bytes(bytes), view);
  if (st != imbrt::Status::ok) return st;

  HostBlob blob;
  const bool fixed = view.number_type == imbrt::NumberType::fixed16;
  blob.number_type = view.number_type;
  blob.plant_id = text(view.metadata.plant_id.data(), view.metadata.plant_id.size());
  blob.control_period_us = view.metadata.control_period_us;
  blob.bridge_horizon_steps = view.metadata.bridge_horizon_steps;
  blob.action_scale = view.metadata.action_scale;
  blob.provenance = text(view.metadata.provenance.data(), view.metadata.provenance.size());
  blob.ve_bound.assign(view.metadata.ve_bound.begin(), view.metadata.ve_bound.begin() + view.metadata.ve_bound_dim);
  for (int n = 0; n < view.network_count; ++n) {
    const imbrt::NetworkView& nv = view.networks[static_cast<std::size_t>(n)];
    HostNetwork net;
    net.role = nv.role;
    net.residual = nv.residual;
    net.input_frac_bits = nv.input_frac_bits;
    net.input_offset = floats(nv.input_offset);
    net.input_scale = floats(nv.input_scale);
    net.output_scale = floats(nv.output_scale);
    net.output_offset = floats(nv.output_offset);
    int in_frac = nv.input_frac_bits;
    for (int k = 0; k < nv.layer_count; ++k) {
      net.layers.push_back(copy_layer(nv.layers[static_cast<std::size_t>(k)], fixed, in_frac));
      in_frac = net.layers.back().output_frac_bits;
    }
    blob.networks.push_back(std::move(net));
  }
  out = std::move(blob);
  return imbrt::Status::ok;
}

}  // namespace imb
