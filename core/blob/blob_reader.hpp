#pragma once
// validate_blob / parse_blob: validates a whole weight blob (format v1 or v2,
// docs/blob-format.md) in the order the spec gives; parse_blob also fills a
// BlobView of spans into the buffer, find_network one network's view.
// Nothing is copied and nothing is allocated; a failed parse leaves `out` in
// an unspecified state (callers keep using their previously loaded models).
#include "core/base/attributes.hpp"
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <span>

#include "core/blob/blob_text.hpp"
#include "core/blob/blob_view.hpp"
#include "core/blob/format.hpp"
#include "core/base/byte_io.hpp"
#include "core/base/crc32.hpp"
#include "core/base/status.hpp"

namespace imbrt {

namespace blob {
inline constexpr std::int64_t kAccumulatorLimit = std::int64_t{1} << 31;

// The record size the spec computes from the dimensions.
constexpr std::uint64_t record_size(std::uint16_t version, NumberType t, int input_dim, int output_dim,
                                    const LayerView* layers, int count) {
  std::uint64_t size = record_fixed_bytes(version, input_dim, output_dim, count);
  for (int k = 0; k < count; ++k) size += layer_payload_bytes(version, t, layers[k].in, layers[k].out);
  return size;
}

IMBRT_LOAD_TIME inline bool all_finite(std::span<const std::byte> f32s) {
  for (std::size_t i = 0; i < f32s.size() / 4; ++i)
    if (!std::isfinite(le::f32_at(f32s, i))) return false;
  return true;
}

IMBRT_LOAD_TIME inline bool all_finite_nonzero(std::span<const std::byte> f32s) {
  for (std::size_t i = 0; i < f32s.size() / 4; ++i) {
    const float v = le::f32_at(f32s, i);
    if (!std::isfinite(v) || v == 0.0f) return false;
  }
  return true;
}

// Normalisation values finite, scales non-zero.
IMBRT_LOAD_TIME inline bool normalisation_ok(const NetworkView& n) {
  return all_finite(n.input_offset) && all_finite_nonzero(n.input_scale) && all_finite_nonzero(n.output_scale) &&
         all_finite(n.output_offset);
}

// |bias| + sum |w| · 32767 < 2^31 for every output row of an int16 layer.
IMBRT_LOAD_TIME inline bool accumulator_headroom_ok(const LayerView& l) {
  for (int o = 0; o < l.out; ++o) {
    std::int64_t worst = le::i32_at(l.bias, o);
    if (worst < 0) worst = -worst;
    for (int i = 0; i < l.in; ++i) {
      const std::int64_t w = le::i16_at(l.weight, static_cast<std::size_t>(o) * l.row_stride + i);
      worst += (w < 0 ? -w : w) * 32767;
    }
    if (worst >= kAccumulatorLimit) return false;
  }
  return true;
}

IMBRT_LOAD_TIME inline Status parse_network_header(std::span<const std::byte> b, std::size_t at, unsigned& seen_roles, NetworkView& n, std::uint32_t& declared_size) {
  const std::uint8_t role = le::u8(b, at + record::kRole);
  if (!is_valid_role(role)) return Status::bad_role;
  if (seen_roles & (1u << role)) return Status::duplicate_role;
  seen_roles |= 1u << role;
  const std::uint8_t flags = le::u8(b, at + record::kFlags);
  if ((flags & ~unsigned{record::kResidualFlag}) != 0 || le::u32(b, at + record::kReserved) != 0)
    return Status::bad_header;
  n.role = static_cast<Role>(role);
  n.layer_count = le::u8(b, at + record::kLayerCount);
  n.residual = (flags & record::kResidualFlag) != 0;
  n.input_frac_bits = le::i8(b, at + record::kInputFracBits);
  n.input_dim = le::u16(b, at + record::kInputDim);
  n.output_dim = le::u16(b, at + record::kOutputDim);
  declared_size = le::u32(b, at + record::kRecordSize);
  if (n.layer_count < 1 || n.layer_count > kMaxLayers) return Status::shape_mismatch;
  if (n.input_dim < 1 || n.input_dim > kMaxDim || n.output_dim < 1 || n.output_dim > kMaxDim)
    return Status::shape_mismatch;
  if (n.residual && n.output_dim > n.input_dim) return Status::shape_mismatch;
  return Status::ok;
}

// Layer descriptors: dimensions and chain, then activations, then Q-formats.
IMBRT_LOAD_TIME inline Status parse_layer_descriptors(std::span<const std::byte> b, std::size_t at, NumberType type, NetworkView& n) {
  for (int k = 0; k < n.layer_count; ++k) {
    const std::size_t d = at + kLayerDescriptorSize * k;
    LayerView& l = n.layers[k];
    l.in = le::u16(b, d + layer::kIn);
    l.out = le::u16(b, d + layer::kOut);
    l.weight_frac_bits = le::i8(b, d + layer::kWeightFracBits);
    l.output_frac_bits = le::i8(b, d + layer::kOutputFracBits);
    if (le::u8(b, d + layer::kReserved) != 0) return Status::bad_header;
    const int expected_in = k == 0 ? n.input_dim : n.layers[k - 1].out;
    if (l.in != expected_in || l.out < 1 || l.out > kMaxDim) return Status::shape_mismatch;
  }
  if (n.layers[n.layer_count - 1].out != n.output_dim) return Status::shape_mismatch;
  for (int k = 0; k < n.layer_count; ++k) {
    const std::uint8_t code = le::u8(b, at + kLayerDescriptorSize * k + layer::kActivation);
    if (!is_valid_activation(code)) return Status::bad_activation;
    n.layers[k].activation = static_cast<Activation>(code);
  }
  const bool fixed = type == NumberType::fixed16;
  auto q_ok = [fixed](int f) { return fixed ? frac_ok(f) : f == 0; };
  if (!q_ok(n.input_frac_bits)) return Status::bad_q_format;
  for (int k = 0; k < n.layer_count; ++k)
    if (!q_ok(n.layers[k].weight_frac_bits) || !q_ok(n.layers[k].output_frac_bits)) return Status::bad_q_format;
  return Status::ok;
}

inline bool all_zero(std::span<const std::byte> b) {
  for (std::byte x : b)
    if (x != std::byte{0}) return false;
  return true;
}

// Assigns the normalisation and payload spans of a record of known size;
// false if a padding byte (v2: after an array, or a row's padding) is not zero.
IMBRT_LOAD_TIME inline bool assign_payload_spans(std::span<const std::byte> record, NumberType type, NetworkView& n) {
  const std::uint16_t v = n.format_version;
  std::size_t at = kNetworkHeaderSize + kLayerDescriptorSize * n.layer_count;
  bool zero_padding = true;
  auto take = [&](std::size_t bytes, std::uint64_t stored) {
    auto s = record.subspan(at, bytes);
    zero_padding = zero_padding && all_zero(record.subspan(at + bytes, stored - bytes));
    at += stored;
    return s;
  };
  n.input_offset = take(kNormValueBytes * n.input_dim, norm_vector_bytes(v, n.input_dim));
  n.input_scale = take(kNormValueBytes * n.input_dim, norm_vector_bytes(v, n.input_dim));
  n.output_scale = take(kNormValueBytes * n.output_dim, norm_vector_bytes(v, n.output_dim));
  n.output_offset = take(kNormValueBytes * n.output_dim, norm_vector_bytes(v, n.output_dim));
  for (int k = 0; k < n.layer_count; ++k) {
    LayerView& l = n.layers[k];
    l.row_stride = weight_row_stride(v, type, l.in);
    const std::size_t row_bytes = static_cast<std::size_t>(l.row_stride) * weight_bytes(type);
    l.weight = take(row_bytes * l.out, weight_array_bytes(v, type, l.in, l.out));
    for (int o = 0; o < l.out && l.row_stride != l.in; ++o)
      zero_padding = zero_padding && all_zero(l.weight.subspan(o * row_bytes + l.in * weight_bytes(type),
                                                               row_bytes - l.in * weight_bytes(type)));
    l.bias = take(kBiasBytes * l.out, bias_array_bytes(v, l.out));
  }
  return zero_padding;
}

// Step 7 for the bound's values (read after check_ve_bound_block): at most
// kMaxVeBoundDim of them, each finite and >= 0 (-0 included).
inline bool ve_bound_values_ok(const BlobMetadata& m) {
  if (m.ve_bound_dim > kMaxVeBoundDim) return false;
  for (int k = 0; k < m.ve_bound_dim; ++k)
    if (!std::isfinite(m.ve_bound[k]) || !(m.ve_bound[k] >= 0.0f)) return false;
  return true;
}

// Step 7: the metadata ranges. A non-finite action_scale keeps its own
// status (non_finite); a finite one must be > 0.
IMBRT_LOAD_TIME inline Status check_metadata(std::span<const std::byte> metadata_block, const BlobMetadata& m) {
  if (!std::isfinite(m.action_scale)) return Status::non_finite;
  if (m.control_period_us < kMinControlPeriodUs || m.control_period_us > kMaxControlPeriodUs ||
      m.bridge_horizon_steps > kMaxBridgeHorizonSteps || !(m.action_scale > 0.0f))
    return Status::bad_metadata;
  if (!text_field_ok(metadata_block.subspan(metadata::kPlantId, metadata::kPlantIdSize), 1) ||
      !text_field_ok(metadata_block.subspan(metadata::kProvenance, metadata::kProvenanceSize), 0))
    return Status::bad_text;
  return ve_bound_values_ok(m) ? Status::ok : Status::bad_ve_bound;
}

// Step 6 for the VE bound block: metadata_size must be what ve_bound_dim
// implies (bad_header), the block must end before the CRC (truncated), and
// its padding must be zero (bad_header).
IMBRT_LOAD_TIME inline Status check_ve_bound_block(std::span<const std::byte> b, std::uint16_t dim) {
  const std::size_t size = metadata_size(dim);
  if (le::u32(b, header::kMetadataSize) != size) return Status::bad_header;
  if (kHeaderSize + size > b.size() - kCrcSize) return Status::truncated;
  for (std::size_t i = metadata::kVeBound + 4u * dim; i < size; ++i)
    if (le::u8(b, kHeaderSize + i) != 0) return Status::bad_header;
  return Status::ok;
}

// Reads the record at `at` into `n` (structure only: role, dimensions, chain,
// activations, Q-formats, size) and sets `next` to the record after it.
IMBRT_LOAD_TIME inline Status read_record(std::span<const std::byte> b, std::uint16_t version, NumberType type, std::size_t at,
                          unsigned& seen_roles, NetworkView& n, std::size_t& next) {
  const std::size_t crc_at = b.size() - kCrcSize;  // framing checked: b.size() == total_size
  n = NetworkView{};
  n.format_version = version;
  if (crc_at - at < kNetworkHeaderSize) return Status::truncated;
  std::uint32_t declared = 0;
  if (Status s = parse_network_header(b, at, seen_roles, n, declared); s != Status::ok) return s;
  if (crc_at - at < kNetworkHeaderSize + kLayerDescriptorSize * n.layer_count) return Status::truncated;
  if (Status s = parse_layer_descriptors(b, at + kNetworkHeaderSize, type, n); s != Status::ok) return s;
  const std::uint64_t expected =
      record_size(version, type, n.input_dim, n.output_dim, n.layers.data(), n.layer_count);
  if (declared != expected || expected > crc_at - at) return Status::truncated;
  if (!assign_payload_spans(b.subspan(at, declared), type, n)) return Status::bad_padding;
  next = at + declared;
  return Status::ok;
}

// One pass over all records with one NetworkView of scratch (so validating
// needs a few hundred bytes of stack, not a view of every network): calls
// check(n) after each record and returns the first failure.
template <class Check>
Status for_each_record(std::span<const std::byte> b, const BlobSummary& summary, NetworkView& n, Check check) {
  std::size_t at = first_record(summary.metadata.ve_bound_dim);
  unsigned seen_roles = 0;
  for (int i = 0; i < summary.network_count; ++i) {
    if (Status s = read_record(b, summary.format_version, summary.number_type, at, seen_roles, n, at); s != Status::ok)
      return s;
    if (Status s = check(i, n); s != Status::ok) return s;
  }
  if (at != b.size() - kCrcSize) return Status::size_mismatch;
  return Status::ok;
}

// Steps 8 and 9: every record's structure, then the values of all records,
// then (fixed point) the overflow rule of every row.
IMBRT_LOAD_TIME inline Status check_records(std::span<const std::byte> b, const BlobSummary& summary) {
  // One check with the pass as data, so the walk over the records is one copy (flash).
  enum class Pass { structure, values, headroom };
  Pass pass = Pass::structure;
  int ve_output_dim = 0;
  auto check = [&](int, const NetworkView& v) {
    switch (pass) {
      case Pass::structure:
        if (v.role == Role::ve) ve_output_dim = v.output_dim;
        return Status::ok;
      case Pass::values:
        if (!normalisation_ok(v)) return Status::non_finite;
        if (summary.number_type == NumberType::float32) {
          for (int k = 0; k < v.layer_count; ++k)
            if (!all_finite(v.layers[k].weight) || !all_finite(v.layers[k].bias)) return Status::non_finite;
        }
        return Status::ok;
      case Pass::headroom:
        for (int k = 0; k < v.layer_count; ++k)
          if (!accumulator_headroom_ok(v.layers[k])) return Status::bad_q_format;
        return Status::ok;
    }
    return Status::ok;
  };
  NetworkView n;
  if (Status s = for_each_record(b, summary, n, check); s != Status::ok) return s;
  // A bound is per VE output: it needs a VE of exactly that dimension.
  const int bound_dim = summary.metadata.ve_bound_dim;
  if (bound_dim != 0 && bound_dim != ve_output_dim) return Status::bad_ve_bound;
  pass = Pass::values;
  if (Status s = for_each_record(b, summary, n, check); s != Status::ok) return s;
  if (summary.number_type != NumberType::fixed16) return Status::ok;
  pass = Pass::headroom;
  return for_each_record(b, summary, n, check);
}

}  // namespace blob

// Validates a whole blob (every step of docs/blob-format.md "Validation") and
// fills `out` with its header and metadata; the networks stay in the buffer
// (find_network). Needs one NetworkView of stack, whatever the network count.
IMBRT_LOAD_TIME inline Status validate_blob(std::span<const std::byte> b, BlobSummary& out) {
  using namespace blob;
  // 1-5: framing and integrity.
  if (b.size() < kMinSize) return Status::truncated;
  for (std::size_t i = 0; i < kMagic.size(); ++i)
    if (le::u8(b, header::kMagic + i) != kMagic[i]) return Status::bad_magic;
  const std::uint16_t version = le::u16(b, header::kVersion);
  if (!is_readable_version(version)) return Status::unsupported_version;
  const std::uint32_t total = le::u32(b, header::kTotalSize);
  if (total > b.size()) return Status::truncated;
  if (total < b.size()) return Status::size_mismatch;
  const std::size_t crc_at = total - kCrcSize;
  if (crc32(b.first(crc_at)) != le::u32(b, crc_at)) return Status::crc_mismatch;

  // 6: header and metadata fields.
  const std::uint8_t number_type = le::u8(b, header::kNumberType);
  const std::uint8_t network_count = le::u8(b, header::kNetworkCount);
  bool reserved_zero = le::u16(b, header::kReserved0) == 0 && le::u32(b, kHeaderSize + metadata::kReserved1) == 0;
  for (std::size_t w = 0; w < header::kReserved1Words; ++w) reserved_zero &= le::u32(b, header::kReserved1 + 4 * w) == 0;
  if (le::u16(b, header::kHeaderSize) != kHeaderSize || !is_valid_number_type(number_type) || network_count < 1 ||
      network_count > kMaxNetworks || !reserved_zero)
    return Status::bad_header;
  const std::uint16_t bound_dim = le::u16(b, kHeaderSize + metadata::kVeBoundDim);
  if (Status s = check_ve_bound_block(b, bound_dim); s != Status::ok) return s;
  out.format_version = version;
  out.number_type = static_cast<NumberType>(number_type);
  out.network_count = network_count;
  BlobMetadata& m = out.metadata;
  const std::span<const std::byte> meta = b.subspan(kHeaderSize, metadata_size(bound_dim));
  m.ve_bound_dim = bound_dim;
  m.ve_bound = {};
  for (int k = 0; k < bound_dim && k < kMaxVeBoundDim; ++k) m.ve_bound[k] = le::f32(meta, metadata::kVeBound + 4u * k);
  for (std::size_t i = 0; i < m.plant_id.size(); ++i) m.plant_id[i] = static_cast<char>(meta[metadata::kPlantId + i]);
  m.control_period_us = le::u32(meta, metadata::kControlPeriodUs);
  m.bridge_horizon_steps = le::u16(meta, metadata::kBridgeHorizonSteps);
  m.action_scale = le::f32(meta, metadata::kActionScale);
  for (std::size_t i = 0; i < m.provenance.size(); ++i)
    m.provenance[i] = static_cast<char>(meta[metadata::kProvenance + i]);
  // 7: metadata ranges and text.
  if (Status s = check_metadata(meta, m); s != Status::ok) return s;
  // 8-9: network records, structure first, then values.
  return check_records(b, out);
}

// The view of network `role` of a blob validate_blob accepted (`summary` is
// what it filled); missing_network if the blob has none.
IMBRT_LOAD_TIME inline Status find_network(std::span<const std::byte> validated, const BlobSummary& summary, Role role, NetworkView& n) {
  std::size_t at = blob::first_record(summary.metadata.ve_bound_dim);
  unsigned seen_roles = 0;
  for (int i = 0; i < summary.network_count; ++i) {
    if (Status s = blob::read_record(validated, summary.format_version, summary.number_type, at, seen_roles, n, at);
        s != Status::ok)
      return s;
    if (n.role == role) return Status::ok;
  }
  return Status::missing_network;
}

// validate_blob, then a view of every network (host tools, tests: a BlobView
// of 8 networks is ~2.8 KB; firmware loads through validate_blob/find_network).
IMBRT_LOAD_TIME inline Status parse_blob(std::span<const std::byte> b, BlobView& out) {
  if (Status s = validate_blob(b, out); s != Status::ok) return s;
  NetworkView n;
  return blob::for_each_record(b, out, n, [&out](int i, const NetworkView& v) {
    out.networks[i] = v;
    return Status::ok;
  });
}

}  // namespace imbrt
