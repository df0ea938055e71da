// upgrade_blob: a valid blob of any readable version re-encoded in the
// current one (or another readable one), checked to carry exactly the same values (bit for bit).
#include <bit>
#include <cstring>
#include <stdexcept>
#include <string>

#include "core/base/byte_io.hpp"
#include "tools/blob/blob_codec.hpp"

namespace imb {
namespace {

bool same_bits(const std::vector<float>& a, const std::vector<float>& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i)
    if (std::bit_cast<std::uint32_t>(a[i]) != std::bit_cast<std::uint32_t>(b[i])) return false;
  return true;
}

bool same_layer(const HostLayer& a, const HostLayer& b) {
  return a.in == b.in && a.out == b.out && a.activation == b.activation && a.weight_frac_bits == b.weight_frac_bits &&
         a.output_frac_bits == b.output_frac_bits && same_bits(a.weight, b.weight) && same_bits(a.bias, b.bias) &&
         a.weight_q == b.weight_q && a.bias_q == b.bias_q;
}

bool same_network(const HostNetwork& a, const HostNetwork& b) {
  if (a.role != b.role || a.residual != b.residual || a.input_frac_bits != b.input_frac_bits ||
      !same_bits(a.input_offset, b.input_offset) || !same_bits(a.input_scale, b.input_scale) ||
      !same_bits(a.output_scale, b.output_scale) || !same_bits(a.output_offset, b.output_offset) ||
      a.layers.size() != b.layers.size())
    return false;
  for (std::size_t k = 0; k < a.layers.size(); ++k)
    if (!same_layer(a.layers[k], b.layers[k])) return false;
  return true;
}

}  // namespace

bool same_contents(const HostBlob& a, const HostBlob& b) {
  if (a.number_type != b.number_type || a.plant_id != b.plant_id || a.control_period_us != b.control_period_us ||
      a.bridge_horizon_steps != b.bridge_horizon_steps ||
      std::bit_cast<std::uint32_t>(a.action_scale) != std::bit_cast<std::uint32_t>(b.action_scale) ||
      a.provenance != b.provenance || a.networks.size() != b.networks.size())
    return false;
  for (std::size_t i = 0; i < a.networks.size(); ++i)
    if (!same_network(a.networks[i], b.networks[i])) return false;
  return true;
}

std::uint16_t blob_version(std::span<const std::uint8_t> bytes) {
  return bytes.size() >= imbrt::blob::header::kVersion + 2
             ? static_cast<std::uint16_t>(bytes[imbrt::blob::header::kVersion] |
                                          (bytes[imbrt::blob::header::kVersion + 1] << 8))
             : 0;
}

std::uint32_t blob_crc_trailer(std::span<const std::uint8_t> bytes) {
  const std::span<const std::byte> b = std::as_bytes(bytes);
  return b.size() >= imbrt::blob::kCrcSize ? imbrt::le::u32(b, b.size() - imbrt::blob::kCrcSize) : 0;
}

HostBlob decode_named_blob(std::span<const std::uint8_t> bytes, const std::string& name) {
  HostBlob blob;
  if (const imbrt::Status st = decode_blob(bytes, blob); st != imbrt::Status::ok)
    throw std::runtime_error(name + ": invalid blob (" + std::string(imbrt::to_string(st)) + ")");
  return blob;
}

std::vector<std::uint8_t> upgrade_blob(std::span<const std::uint8_t> bytes, const std::string& name,
                                       std::uint16_t version) {
  const HostBlob old_contents = decode_named_blob(bytes, name);
  if (blob_version(bytes) == version) return {bytes.begin(), bytes.end()};
  std::vector<std::uint8_t> upgraded = encode_blob(old_contents, version);
  HostBlob new_contents;
  if (decode_blob(upgraded, new_contents) != imbrt::Status::ok || !same_contents(old_contents, new_contents))
    throw std::logic_error(name + ": the re-encoded blob does not read back the same values");
  return upgraded;
}

}  // namespace imb
