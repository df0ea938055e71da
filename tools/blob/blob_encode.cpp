// encode_blob: HostBlob -> bytes, exactly per docs/blob-format.md (v2 by
// default; v1 on request, for tests and older readers).
#include <array>
#include <cmath>
#include <stdexcept>
#include <string>

#include "core/base/byte_io.hpp"
#include "core/base/crc32.hpp"
#include "core/blob/blob_text.hpp"
#include "core/blob/format.hpp"
#include "tools/blob/blob_codec.hpp"
#include "tools/blob/byte_writer.hpp"

namespace imb {
namespace {

namespace fmt = imbrt::blob;
using imbrt::kMaxDim;
using imbrt::kMaxLayers;
using imbrt::kMaxNetworks;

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
    fail(name + ": layer count " + std::to_string(layers) + " not in 1.." + std::to_string(kMaxLayers));
  const std::size_t in = static_cast<std::size_t>(net.input_dim());
  const std::size_t out = static_cast<std::size_t>(net.output_dim());
  require_size(net.input_offset.size(), in, name + ".input_offset");
  require_size(net.input_scale.size(), in, name + ".input_scale");
  require_size(net.output_scale.size(), out, name + ".output_scale");
  require_size(net.output_offset.size(), out, name + ".output_offset");
  const std::string frac_range = "0.." + std::to_string(fmt::kMaxFracBits);
  if (type == NumberType::fixed16 && !fmt::frac_ok(net.input_frac_bits))
    fail(name + ".input_frac_bits out of " + frac_range);
  int prev_out = net.layers.front().in;
  for (std::size_t k = 0; k < layers; ++k) {
    const HostLayer& l = net.layers[k];
    const std::string lname = name + ".layers[" + std::to_string(k) + "]";
    if (l.in < 1 || l.in > kMaxDim || l.out < 1 || l.out > kMaxDim)
      fail(lname + ": dims " + std::to_string(l.in) + "x" + std::to_string(l.out) + " not in 1.." + std::to_string(kMaxDim));
    if (l.in != prev_out) fail(lname + ".in does not equal the previous layer's out");
    prev_out = l.out;
    const std::size_t n_w = static_cast<std::size_t>(l.in) * static_cast<std::size_t>(l.out);
    if (type == NumberType::float32) {
      require_size(l.weight.size(), n_w, lname + ".weight");
      require_size(l.bias.size(), static_cast<std::size_t>(l.out), lname + ".bias");
    } else {
      require_size(l.weight_q.size(), n_w, lname + ".weight_q");
      require_size(l.bias_q.size(), static_cast<std::size_t>(l.out), lname + ".bias_q");
      if (!fmt::frac_ok(l.weight_frac_bits) || !fmt::frac_ok(l.output_frac_bits))
        fail(lname + ": frac bits out of " + frac_range);
    }
  }
  if (net.residual && out > in) fail(name + ": residual requires output_dim <= input_dim");
}

// Fixed-layout blocks are filled field by field at format.hpp's offsets
// (reserved bytes stay zero), then appended.
template <std::size_t N>
using Block = std::array<std::byte, N>;

void write_network(ByteWriter& w, const HostNetwork& net, NumberType type, std::uint16_t version) {
  namespace rec = fmt::record;
  namespace lay = fmt::layer;
  using imbrt::le::put_u16;
  using imbrt::le::put_u8;
  const bool fixed = type == NumberType::fixed16;
  const std::size_t start = w.size();
  Block<fmt::kNetworkHeaderSize> head{};
  put_u8(head, rec::kRole, static_cast<std::uint8_t>(net.role));
  put_u8(head, rec::kLayerCount, static_cast<std::uint8_t>(net.layers.size()));
  put_u8(head, rec::kFlags, net.residual ? rec::kResidualFlag : 0u);
  put_u8(head, rec::kInputFracBits, static_cast<std::uint8_t>(fixed ? net.input_frac_bits : 0));
  put_u16(head, rec::kInputDim, static_cast<std::uint16_t>(net.input_dim()));
  put_u16(head, rec::kOutputDim, static_cast<std::uint16_t>(net.output_dim()));
  w.bytes(head);  // record_size patched below
  for (const HostLayer& l : net.layers) {
    Block<fmt::kLayerDescriptorSize> d{};
    put_u16(d, lay::kIn, static_cast<std::uint16_t>(l.in));
    put_u16(d, lay::kOut, static_cast<std::uint16_t>(l.out));
    put_u8(d, lay::kActivation, static_cast<std::uint8_t>(l.activation));
    put_u8(d, lay::kWeightFracBits, static_cast<std::uint8_t>(fixed ? l.weight_frac_bits : 0));
    put_u8(d, lay::kOutputFracBits, static_cast<std::uint8_t>(fixed ? l.output_frac_bits : 0));
    w.bytes(d);
  }
  // Arrays start at the version's alignment (the record starts aligned), rows at its stride.
  const std::size_t align = fmt::array_alignment(version);
  auto f32s = [&](const std::vector<float>& values) {
    for (float v : values) w.f32(v);
    w.pad_to(align);
  };
  f32s(net.input_offset);
  f32s(net.input_scale);
  f32s(net.output_scale);
  f32s(net.output_offset);
  for (const HostLayer& l : net.layers) {
    if (fixed) {
      const int stride = fmt::weight_row_stride(version, type, l.in);
      for (int o = 0; o < l.out; ++o)
        for (int i = 0; i < stride; ++i)
          w.i16(i < l.in ? l.weight_q[static_cast<std::size_t>(o) * l.in + i] : std::int16_t{0});
      w.pad_to(align);
      for (std::int32_t v : l.bias_q) w.i32(v);
      w.pad_to(align);
    } else {
      f32s(l.weight);
      f32s(l.bias);
    }
  }
  w.patch_u32(start + rec::kRecordSize, static_cast<std::uint32_t>(w.size() - start));
}

// The reader's metadata ranges (docs/blob-format.md), checked here so that a
// producer learns which field is wrong instead of writing a refused blob.
void check_metadata(const HostBlob& blob) {
  namespace b = fmt;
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
  if (!text_ok(blob.plant_id, fmt::metadata::kPlantIdSize, 1))
    fail("plant_id must be 1.." + std::to_string(fmt::metadata::kPlantIdSize) +
         " bytes of UTF-8 without control characters");
  if (!text_ok(blob.provenance, fmt::metadata::kProvenanceSize, 0))
    fail("provenance must be at most " + std::to_string(fmt::metadata::kProvenanceSize) +
         " bytes of UTF-8 without control characters");
  if (blob.ve_bound.empty()) return;
  const HostNetwork* ve = blob.find(Role::ve);
  if (ve == nullptr || static_cast<int>(blob.ve_bound.size()) != ve->output_dim())
    fail("ve_bound has " + std::to_string(blob.ve_bound.size()) + " entries; it needs a VE network with as many outputs");
  if (blob.ve_bound.size() > static_cast<std::size_t>(b::kMaxVeBoundDim))
    fail("ve_bound has more than " + std::to_string(b::kMaxVeBoundDim) + " entries");
  for (float v : blob.ve_bound)
    if (!std::isfinite(v) || !(v >= 0.0f)) fail("ve_bound entry " + std::to_string(v) + " must be finite and >= 0");
}

void write_header_and_metadata(ByteWriter& w, const HostBlob& blob, std::uint16_t version) {
  namespace hdr = fmt::header;
  namespace meta = fmt::metadata;
  using namespace imbrt::le;
  Block<fmt::first_record(fmt::kMaxVeBoundDim)> block{};  // the largest metadata block, zero padding included
  const std::size_t bound_dim = blob.ve_bound.size();
  const std::span<std::byte> b = std::span(block).first(fmt::first_record(bound_dim));
  for (std::size_t i = 0; i < fmt::kMagic.size(); ++i) put_u8(b, hdr::kMagic + i, fmt::kMagic[i]);
  put_u16(b, hdr::kVersion, version);
  put_u16(b, hdr::kHeaderSize, static_cast<std::uint16_t>(fmt::kHeaderSize));
  put_u8(b, hdr::kNumberType, static_cast<std::uint8_t>(blob.number_type));
  put_u8(b, hdr::kNetworkCount, static_cast<std::uint8_t>(blob.networks.size()));
  put_u32(b, hdr::kMetadataSize, static_cast<std::uint32_t>(fmt::metadata_size(bound_dim)));
  const std::span<std::byte> m = b.subspan(fmt::kHeaderSize, fmt::metadata_size(bound_dim));
  auto put_text = [&](std::size_t at, const std::string& t) {  // lengths checked, NUL padding already there
    for (std::size_t i = 0; i < t.size(); ++i) m[at + i] = static_cast<std::byte>(t[i]);
  };
  put_text(meta::kPlantId, blob.plant_id);
  put_u32(m, meta::kControlPeriodUs, blob.control_period_us);
  put_u16(m, meta::kBridgeHorizonSteps, blob.bridge_horizon_steps);
  put_f32(m, meta::kActionScale, blob.action_scale);
  put_text(meta::kProvenance, blob.provenance);
  put_u16(m, meta::kVeBoundDim, static_cast<std::uint16_t>(bound_dim));
  for (std::size_t k = 0; k < bound_dim; ++k) put_f32(m, meta::kVeBound + 4 * k, blob.ve_bound[k]);
  w.bytes(b);  // total_size patched by the caller
}

}  // namespace

std::vector<std::uint8_t> encode_blob(const HostBlob& blob, std::uint16_t version) {
  if (!fmt::is_readable_version(version)) fail("format version " + std::to_string(version) + " unknown");
  const auto count = blob.networks.size();
  if (count < 1 || count > kMaxNetworks)
    fail("network count " + std::to_string(count) + " not in 1.." + std::to_string(kMaxNetworks));
  check_metadata(blob);
  if (blob.number_type != NumberType::float32 && blob.number_type != NumberType::fixed16)
    fail("unknown number_type");
  for (std::size_t i = 0; i < count; ++i)
    check_network(blob.networks[i], blob.number_type, "networks[" + std::to_string(i) + "]");

  std::vector<std::uint8_t> bytes;
  ByteWriter w(bytes);
  write_header_and_metadata(w, blob, version);
  for (const HostNetwork& net : blob.networks) write_network(w, net, blob.number_type, version);
  w.patch_u32(fmt::header::kTotalSize, static_cast<std::uint32_t>(bytes.size() + fmt::kCrcSize));
  w.u32(imbrt::crc32(std::as_bytes(std::span(bytes))));
  return bytes;
}

}  // namespace imb
