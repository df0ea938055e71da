// encode_blob: HostBlob -> bytes, exactly per docs/blob-format.md.
#include <cmath>
#include <stdexcept>
#include <string>

#include "core/blob/blob_reader.hpp"
#include "core/blob/blob_text.hpp"
#include "tools/blob/blob_codec.hpp"
#include "tools/blob/byte_writer.hpp"
#include "core/base/crc32.hpp"

namespace imb {
namespace {

[[noreturn]] void fail(const std::string& what) {
  throw std::invalid_argument("encode_blob: " + what);
}

void require_size(std::size_t got, std::size_t want, const std::string& what) {
  if (got != want)
    fail(what + " has " + std::to_string(got) + " values, expected " + std::to_string(want));
}

void check_network(const HostNetwork& net, NumberType type, const std::string& name) {
  const auto layers = net.layers.size();
  if (layers < 1 || layers > kMaxLayers)
    fail(name + ": layer count " + std::to_string(layers) + " not in 1..8");
  const std::size_t in = static_cast<std::size_t>(net.input_dim());
  const std::size_t out = static_cast<std::size_t>(net.output_dim());
  require_size(net.input_offset.size(), in, name + ".input_offset");
  require_size(net.input_scale.size(), in, name + ".input_scale");
  require_size(net.output_scale.size(), out, name + ".output_scale");
  require_size(net.output_offset.size(), out, name + ".output_offset");
  if (type == NumberType::fixed16 && (net.input_frac_bits < 0 || net.input_frac_bits > 15))
    fail(name + ".input_frac_bits out of 0..15");
  int prev_out = net.layers.front().in;
  for (std::size_t k = 0; k < layers; ++k) {
    const HostLayer& l = net.layers[k];
    const std::string lname = name + ".layers[" + std::to_string(k) + "]";
    if (l.in < 1 || l.in > kMaxDim || l.out < 1 || l.out > kMaxDim)
      fail(lname + ": dims " + std::to_string(l.in) + "x" + std::to_string(l.out) + " not in 1..256");
    if (l.in != prev_out) fail(lname + ".in does not equal the previous layer's out");
    prev_out = l.out;
    const std::size_t n_w = static_cast<std::size_t>(l.in) * static_cast<std::size_t>(l.out);
    if (type == NumberType::float32) {
      require_size(l.weight.size(), n_w, lname + ".weight");
      require_size(l.bias.size(), static_cast<std::size_t>(l.out), lname + ".bias");
    } else {
      require_size(l.weight_q.size(), n_w, lname + ".weight_q");
      require_size(l.bias_q.size(), static_cast<std::size_t>(l.out), lname + ".bias_q");
      if (l.weight_frac_bits < 0 || l.weight_frac_bits > 15 || l.output_frac_bits < 0 ||
          l.output_frac_bits > 15)
        fail(lname + ": frac bits out of 0..15");
    }
  }
  if (net.residual && out > in) fail(name + ": residual requires output_dim <= input_dim");
}

void write_network(ByteWriter& w, const HostNetwork& net, NumberType type) {
  const bool fixed = type == NumberType::fixed16;
  const std::size_t start = w.size();
  w.u8(static_cast<std::uint8_t>(net.role));
  w.u8(static_cast<std::uint8_t>(net.layers.size()));
  w.u8(net.residual ? 1u : 0u);
  w.i8(static_cast<std::int8_t>(fixed ? net.input_frac_bits : 0));
  w.u16(static_cast<std::uint16_t>(net.input_dim()));
  w.u16(static_cast<std::uint16_t>(net.output_dim()));
  const std::size_t record_size_at = w.size();
  w.u32(0);  // record_size, patched below
  w.u32(0);  // reserved
  for (const HostLayer& l : net.layers) {
    w.u16(static_cast<std::uint16_t>(l.in));
    w.u16(static_cast<std::uint16_t>(l.out));
    w.u8(static_cast<std::uint8_t>(l.activation));
    w.i8(static_cast<std::int8_t>(fixed ? l.weight_frac_bits : 0));
    w.i8(static_cast<std::int8_t>(fixed ? l.output_frac_bits : 0));
    w.u8(0);
  }
  for (float v : net.input_offset) w.f32(v);
  for (float v : net.input_scale) w.f32(v);
  for (float v : net.output_scale) w.f32(v);
  for (float v : net.output_offset) w.f32(v);
  for (const HostLayer& l : net.layers) {
    if (fixed) {
      for (std::int16_t v : l.weight_q) w.i16(v);
      for (std::int32_t v : l.bias_q) w.i32(v);
    } else {
      for (float v : l.weight) w.f32(v);
      for (float v : l.bias) w.f32(v);
    }
  }
  w.patch_u32(record_size_at, static_cast<std::uint32_t>(w.size() - start));
}

// The reader's metadata ranges (docs/blob-format.md), checked here so that a
// producer learns which field is wrong instead of writing a refused blob.
void check_metadata(const HostBlob& blob) {
  namespace b = imbrt::blob;
  if (blob.control_period_us < b::kMinControlPeriodUs || blob.control_period_us > b::kMaxControlPeriodUs)
    fail("control_period_us " + std::to_string(blob.control_period_us) + " not in " +
         std::to_string(b::kMinControlPeriodUs) + ".." + std::to_string(b::kMaxControlPeriodUs));
  if (blob.bridge_horizon_steps > b::kMaxBridgeHorizonSteps)
    fail("bridge_horizon_steps " + std::to_string(blob.bridge_horizon_steps) + " not in 0.." +
         std::to_string(b::kMaxBridgeHorizonSteps));
  if (!std::isfinite(blob.action_scale) || !(blob.action_scale > 0.0f))
    fail("action_scale " + std::to_string(blob.action_scale) + " must be finite and > 0");
  auto text_ok = [](const std::string& t, std::size_t field, std::size_t min_length) {
    std::vector<std::byte> padded(field, std::byte{0});
    for (std::size_t i = 0; i < t.size() && i < field; ++i) padded[i] = static_cast<std::byte>(t[i]);
    return t.size() <= field && t.find('\0') == std::string::npos && b::text_field_ok(padded, min_length);
  };
  if (!text_ok(blob.plant_id, kPlantIdSize, 1))
    fail("plant_id must be 1..16 bytes of UTF-8 without control characters");
  if (!text_ok(blob.provenance, kProvenanceSize, 0))
    fail("provenance must be at most 96 bytes of UTF-8 without control characters");
}

}  // namespace

std::vector<std::uint8_t> encode_blob(const HostBlob& blob) {
  const auto count = blob.networks.size();
  if (count < 1 || count > kMaxNetworks)
    fail("network count " + std::to_string(count) + " not in 1..8");
  if (blob.plant_id.size() > kPlantIdSize) fail("plant_id longer than 16 bytes");
  if (blob.provenance.size() > kProvenanceSize) fail("provenance longer than 96 bytes");
  check_metadata(blob);
  if (blob.number_type != NumberType::float32 && blob.number_type != NumberType::fixed16)
    fail("unknown number_type");
  for (std::size_t i = 0; i < count; ++i)
    check_network(blob.networks[i], blob.number_type, "networks[" + std::to_string(i) + "]");

  std::vector<std::uint8_t> bytes;
  ByteWriter w(bytes);
  // Header (32 bytes).
  w.text("IMBR", 4);
  w.u16(1);  // format_version
  w.u16(static_cast<std::uint16_t>(kHeaderSize));
  w.u32(0);  // total_size, patched below
  w.u8(static_cast<std::uint8_t>(blob.number_type));
  w.u8(static_cast<std::uint8_t>(count));
  w.u16(0);
  w.u32(static_cast<std::uint32_t>(kMetadataSize));
  w.zeros(12);
  // Metadata (128 bytes).
  w.text(blob.plant_id, kPlantIdSize);
  w.u32(blob.control_period_us);
  w.u16(blob.bridge_horizon_steps);
  w.u16(0);
  w.f32(blob.action_scale);
  w.u32(0);
  w.text(blob.provenance, kProvenanceSize);
  for (const HostNetwork& net : blob.networks) write_network(w, net, blob.number_type);
  w.patch_u32(8, static_cast<std::uint32_t>(bytes.size() + kCrcSize));
  w.u32(imbrt::crc32(std::as_bytes(std::span(bytes))));
  return bytes;
}

}  // namespace imb
